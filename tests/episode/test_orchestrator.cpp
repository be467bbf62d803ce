// The orchestrator end to end: it spawns the four node processes, runs episodes of a
// scenario with the oracle, and leaves a complete run directory; a sim_bridge killed with
// SIGKILL mid-run has its environment restarted and its episode run again, none lost or
// counted twice; a stalled episode runs again; what a killed run left in shared memory goes
// as the next run starts; bad input fails at once, before anything is spawned.
#include "orchestrator_fixture.hpp"

#include <algorithm>
#include <fstream>
#include <set>

#include "follow_node/env_link.hpp"
#include "rosgraph_msgs/msg/ClockPubSubTypes.h"
#include "orchestrator/report.hpp"
#include "orchestrator/run_dir.hpp"
#include "reward_monitor/episode_csv.hpp"

namespace {

using namespace follow::testing;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST_F(Orchestrator, OracleEpisodesLeaveACompleteRunDirectory) {
  auto run = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "3", "--out", dir_.string()});
  const auto status = run.wait_for(120s);
  ASSERT_TRUE(status.has_value()) << "the run did not finish";
  ASSERT_TRUE(status->ok()) << status->describe();
  for (const char* f : {"config.json", "episodes.csv", "summary.json", "report.md", "run_log.jsonl", "actions.jsonl",
                        "plots/episodes.png", "plots/clip_episode_0.png"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  EXPECT_TRUE(csv.problems.empty());
  ASSERT_EQ(csv.episodes.size(), 3u);
  for (const auto& e : csv.episodes) {
    EXPECT_FALSE(e.failed) << "the oracle failed episode " << e.id.episode;
    EXPECT_EQ(e.length, 150);
  }
  EXPECT_NE(slurp(dir_ / "summary.json").find("\"failures\":0"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "report.md").find("| test_base_square | 3 | 0.00 |"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "config.json").find("\"git_revision\""), std::string::npos);
}

TEST_F(Orchestrator, TheSafeOracleFollowsThroughARoomWithObstacles) {
  // The teacher of --safe-teacher as a policy: each environment's baseline_policy gets the
  // world of its scenario, and it follows the person past the fifth test's obstacles.
  auto run = start({"eval", "test_irregular_room", "--policy", "safe-oracle", "--episodes", "2", "--envs", "2",
                    "--out", dir_.string()});
  const auto status = run.wait_for(120s);
  ASSERT_TRUE(status && status->ok()) << (status ? status->describe() : "did not finish");
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  ASSERT_EQ(csv.episodes.size(), 2u);
  for (const auto& e : csv.episodes) EXPECT_EQ(e.length, 150) << "episode " << e.id.episode << " failed";
  EXPECT_NE(slurp(dir_ / "config.json").find("\"policy\":\"safe-oracle\""), std::string::npos);
}

TEST_F(Orchestrator, TheSafeOracleThatLeadsIsTheTeacherExitsAsksWithTheSameLead) {
  // baseline_policy with a lead of half a second over DDS; the in-process replay's teacher
  // with the same lead takes the action it took at (nearly) every state, the one without a
  // lead at fewer (about 0.91 of them when this was written: the lead changes only the
  // turns of a close, nearly centred person): the lead is the same rule in both.
  const auto run = dir_ / "lead";
  auto a = start({"eval", "test_base_square", "--policy", "safe-oracle", "--oracle-lead", "0.5", "--episodes", "2",
                  "--envs", "2", "--out", run.string()});
  const auto sa = a.wait_for(120s);
  ASSERT_TRUE(sa && sa->ok()) << (sa ? sa->describe() : "did not finish");
  EXPECT_NE(slurp(run / "config.json").find("\"policy\":\"safe-oracle (lead 0.5 s)\""), std::string::npos);
  auto led = start({"exits", run.string(), "--teacher-lead", "0.5"});
  const auto sl = led.wait_for(60s);
  ASSERT_TRUE(sl && sl->code == 0) << slurp(run / "exits.md");
  // A tie at a state (the person straight ahead, exactly 2 m off) may break either way.
  const auto [acted, agreed] = teacher_agreement(run / "exits.csv");
  ASSERT_GT(acted, 200);
  EXPECT_GE(agreed, acted * 98 / 100);
  auto plain = start({"exits", run.string()});
  const auto sp = plain.wait_for(60s);
  ASSERT_TRUE(sp && sp->code == 0) << slurp(run / "exits.md");
  const auto [plain_acted, plain_agreed] = teacher_agreement(run / "exits.csv");
  EXPECT_LT(plain_agreed, plain_acted * 95 / 100);
}

TEST_F(Orchestrator, KilledSimBridgeIsRestartedAndItsEpisodeRunAgain) {
  // The run in a domain of the test's choosing, whose judgements the test hears: sim_bridge
  // is killed in the middle of episode 1, once its 20th step is judged. (Killing it when
  // the first episode reaches the CSV could land between two episodes, where the restart
  // interrupts none.)
  const int domain = 140 + static_cast<int>(getpid() % 80);
  StepListener listener(domain);
  // A stall timeout well inside the test's wait: should the mended graph lose a message
  // (rare, under load), the watchdogs run the episode again before the test gives up.
  auto run = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "4", "--stall-timeout", "15",
                    "--out", dir_.string()},
                   domain);
  ASSERT_FALSE(listener.signal_at(1, 20, run.pid(), "sim_bridge", SIGKILL).empty())
      << "never heard step 20 of episode 1, or found no sim_bridge to kill";
  const auto status = run.wait_for(120s);
  ASSERT_TRUE(status.has_value() && status->ok()) << (status ? status->describe() : "did not finish");
  // Every episode is there once as a finished attempt (an abandoned attempt can also be
  // on disk if it ended as the node died; the report keeps the latest attempt).
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  const auto attempts = attempts_of(csv.episodes);
  ASSERT_EQ(attempts.size(), 4u);
  for (std::uint32_t e = 0; e < 4; ++e) ASSERT_TRUE(attempts.count(e)) << "episode " << e << " lost";
  EXPECT_NE(slurp(dir_ / "report.md").find("| test_base_square | 4 |"), std::string::npos) << slurp(dir_ / "report.md");
  const std::string log = slurp(dir_ / "run_log.jsonl");
  EXPECT_NE(log.find("\"event\":\"retry\""), std::string::npos) << log;
  EXPECT_NE(log.find("\"node\":\"sim_bridge\""), std::string::npos) << log;
  bool retried_attempt = false;
  for (const auto& [e, a] : attempts) retried_attempt = retried_attempt || a.count(1) > 0;
  EXPECT_TRUE(retried_attempt) << "the interrupted episode should be recorded as attempt 1";
  for (const auto& e : csv.episodes) EXPECT_FALSE(e.failed) << "episode " << e.id.episode << " failed";
  EXPECT_EQ(counter(dir_ / "summary.json", "retried"),
            static_cast<std::uint64_t>(follow::orchestrator::count_retries((dir_ / "run_log.jsonl").string())))
      << log;
  // The new sim_bridge's clock started past its predecessor's: no survivor can pair a
  // message of the dead process with one of the new at the same stamp.
  EXPECT_GE(listener.latest_stamp_ns(), 100000000LL * 1000000000LL);
}

// `episodes` oracle episodes of test_base_square with a 2 s stall timeout, the policy
// frozen (SIGSTOP) at step 20 of episode 1 for `frozen_for`; the run must end well.
class Frozen : public Orchestrator {
 protected:
  void run_with_the_policy_frozen(int domain_offset, int episodes, std::chrono::milliseconds frozen_for) {
    const int domain = 140 + static_cast<int>((getpid() + domain_offset) % 80);
    StepListener listener(domain);
    auto run = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", std::to_string(episodes),
                      "--stall-timeout", "2", "--heartbeat-timeout", "120", "--out", dir_.string()},
                     domain);
    const std::vector<pid_t> frozen = listener.signal_at(1, 20, run.pid(), "baseline_policy", SIGSTOP);
    ASSERT_FALSE(frozen.empty()) << "never heard step 20 of episode 1, or found no policy to freeze";
    std::this_thread::sleep_for(frozen_for);
    for (pid_t p : frozen) ::kill(p, SIGCONT);
    const auto status = run.wait_for(120s);
    ASSERT_TRUE(status.has_value() && status->ok()) << (status ? status->describe() : "did not finish");
  }
};

TEST_F(Frozen, AStalledEpisodeRunsAgain) {
  // Frozen for longer than the stall timeout but well inside the heartbeat timeout and the
  // DDS lease (5 s): every node is alive, nothing steps. The episode runs again as a later
  // attempt, and the run ends with every episode once.
  ASSERT_NO_FATAL_FAILURE(run_with_the_policy_frozen(40, 3, 3500ms));
  const std::string log = slurp(dir_ / "run_log.jsonl");
  EXPECT_NE(log.find("\"reason\":\"stalled, no step for 2 s (steps: "), std::string::npos) << log;
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  auto attempts = attempts_of(csv.episodes);
  ASSERT_EQ(attempts.size(), 3u);
  EXPECT_GE(*attempts[1].begin(), 1u) << "the stalled episode should be recorded as a later attempt";
  for (const auto& e : csv.episodes) EXPECT_FALSE(e.failed) << "episode " << e.id.episode << " failed";
  EXPECT_NE(slurp(dir_ / "report.md").find("| test_base_square | 3 |"), std::string::npos) << slurp(dir_ / "report.md");
}

// Before restarted nodes talked UDP only, about 1 run in 6 of this test failed: the
// policy restarted after the freeze never heard a RESET, nor did the five restarts after
// it (likely their shared-memory port, the frozen process's; see restart()).
TEST_F(Frozen, ANodePausedPastItsDdsLeaseStillEndsTheRun) {
  // Frozen for 7 s, past the 5 s DDS lease: the other participants drop the policy's and
  // find it again when it wakes. Retries of the episode may stall too until they do (or,
  // where the messages never flow again, until the environment's nodes are restarted after
  // three stalls); either way the run ends with every episode once.
  ASSERT_NO_FATAL_FAILURE(run_with_the_policy_frozen(50, 2, 7000ms));
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  ASSERT_EQ(attempts_of(csv.episodes).size(), 2u);
  EXPECT_GE(counter(dir_ / "summary.json", "retried"), 1u) << slurp(dir_ / "run_log.jsonl");
  for (const auto& e : csv.episodes) EXPECT_FALSE(e.failed) << "episode " << e.id.episode << " failed";
}

// The episodes of a run, as sorted CSV lines: what a run's results are, whatever the order
// its environments finished them in.
std::vector<std::string> sorted_episode_lines(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::string> lines;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) lines.push_back(line);
  std::sort(lines.begin(), lines.end());
  return lines;
}

TEST_F(Orchestrator, TwoRunsAtOnceAndTwoEnvironmentsGiveTheResultsOfOneRunAlone) {
  const auto alone = dir_ / "alone", envs = dir_ / "two_envs", beside = dir_ / "beside";
  auto a = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "4", "--out", alone.string()});
  const auto sa = a.wait_for(120s);
  ASSERT_TRUE(sa && sa->ok()) << (sa ? sa->describe() : "did not finish");
  // Two runs at once, one of them with two environment instances: each claims its own DDS
  // domain, so neither hears the other.
  auto b = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "4", "--envs", "2", "--out", envs.string()});
  auto c = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "4", "--out", beside.string()});
  const auto sb = b.wait_for(180s);
  const auto sc = c.wait_for(180s);
  ASSERT_TRUE(sb && sb->ok()) << (sb ? sb->describe() : "did not finish");
  ASSERT_TRUE(sc && sc->ok()) << (sc ? sc->describe() : "did not finish");
  const auto expected = sorted_episode_lines(alone / "episodes.csv");
  ASSERT_EQ(expected.size(), 4u);
  EXPECT_EQ(sorted_episode_lines(envs / "episodes.csv"), expected);
  EXPECT_EQ(sorted_episode_lines(beside / "episodes.csv"), expected);
  EXPECT_NE(slurp(envs / "config.json").find("\"envs\":2"), std::string::npos);
  EXPECT_NE(slurp(alone / "config.json").find("\"domain\":"), std::string::npos);
  EXPECT_NE(slurp(envs / "config.json").substr(slurp(envs / "config.json").find("\"domain\":"), 14),
            slurp(beside / "config.json").substr(slurp(beside / "config.json").find("\"domain\":"), 14))
      << "two runs at once shared a DDS domain";
}

TEST_F(Orchestrator, ReplayingARunsActionsReproducesItsObservationsAndATamperedLogDoesNot) {
  const auto run = dir_ / "run";
  auto a = start({"eval", "test_base_square", "--policy", "random", "--episodes", "4", "--envs", "2", "--out", run.string()});
  const auto sa = a.wait_for(120s);
  ASSERT_TRUE(sa && sa->ok()) << (sa ? sa->describe() : "did not finish");
  ASSERT_TRUE(fs::exists(run / "actions.jsonl"));
  auto r = start({"replay", run.string(), "--out", (dir_ / "replay").string()});
  const auto sr = r.wait_for(120s);
  ASSERT_TRUE(sr.has_value());
  EXPECT_EQ(sr->code, 0) << slurp(dir_ / "replay" / "actions.jsonl") << "\n---\n" << slurp(run / "actions.jsonl");
  EXPECT_EQ(sorted_episode_lines(dir_ / "replay" / "episodes.csv"), sorted_episode_lines(run / "episodes.csv"));

  // The same actions played again in process on ground truth, without the nodes: every
  // episode ends as the run's did, and each of its states is a line of exits.csv.
  auto x = start({"exits", run.string()});
  const auto sx = x.wait_for(120s);
  ASSERT_TRUE(sx.has_value());
  EXPECT_EQ(sx->code, 0) << slurp(run / "exits.md");
  EXPECT_NE(slurp(run / "exits.md").find("4 finished episodes"), std::string::npos) << slurp(run / "exits.md");
  const auto episodes = follow::reward::read_episode_csv((run / "episodes.csv").string()).episodes;
  std::size_t states = 0;
  for (const auto& e : episodes) states += static_cast<std::size_t>(e.length) + 1;
  const std::string csv = slurp(run / "exits.csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), states + 1);

  // Change the first action of one episode: the replay now sees other frames.
  std::string log = slurp(run / "actions.jsonl");
  const auto at = log.find("\"actions\":\"") + 11;
  log[at] = log[at] == '0' ? '1' : '0';
  std::ofstream(run / "actions.jsonl") << log;
  auto t = start({"replay", run.string(), "--out", (dir_ / "tampered").string()});
  const auto st = t.wait_for(120s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 3) << "a replay of other actions passed the check";
}

TEST_F(Orchestrator, TheColourTrackerFollowsFromFramesAlone) {
  // The vision baseline that follows: its episodes run far longer than the random floor's
  // (about 17 steps; the tracker reached the 150-step limit in most of these when this was
  // written).
  auto a = start({"eval", "test_base_square", "--policy", "tracker", "--episodes", "4", "--envs", "2", "--out", dir_.string()});
  const auto sa = a.wait_for(180s);
  ASSERT_TRUE(sa && sa->ok()) << (sa ? sa->describe() : "did not finish");
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  ASSERT_EQ(csv.episodes.size(), 4u);
  double steps = 0;
  for (const auto& e : csv.episodes) steps += e.length;
  EXPECT_GE(steps / 4, 60.0) << slurp(dir_ / "episodes.csv");
  EXPECT_NE(slurp(dir_ / "config.json").find("tracker"), std::string::npos);
}

const fs::path kShm = "/dev/shm";
const std::string kSegmentPrefix = "fastrtps_";

// A file of a Fast DDS participant's segment (its per-port segments are shared and stay by
// design: the next participant in the same domain opens them again).
bool participant_file(const std::string& name) {
  return name.rfind(kSegmentPrefix, 0) == 0 && name.find("port") == std::string::npos;
}

// Fast DDS's shared-memory segments of participants.
std::set<std::string> participant_segments() {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(kShm))
    if (participant_file(e.path().filename().string())) out.insert(e.path().filename().string());
  return out;
}

// At least `n` episodes of `dir`'s run are on disk within 60 s.
bool episodes_within_60s(const fs::path& dir, std::size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(dir / "episodes.csv") &&
        follow::reward::read_episode_csv((dir / "episodes.csv").string()).episodes.size() >= n)
      return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

// The segments some live process maps: another DDS program on this machine (a training run
// beside the tests) holds its own; those a dead node left are mapped by no one.
std::set<std::string> mapped_segments() {
  const std::string dir = (kShm / kSegmentPrefix).string();
  std::set<std::string> out;
  for (const auto& proc : fs::directory_iterator("/proc")) {
    std::ifstream maps(proc.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(dir);
      if (at != std::string::npos) out.insert(line.substr(at + dir.size() - kSegmentPrefix.size()));
    }
  }
  return out;
}

TEST_F(Orchestrator, SigintStopsEverythingAndLeavesAConsistentRunDirectory) {
  const auto before = participant_segments();
  auto run = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "50", "--out", dir_.string()});
  episodes_within_60s(dir_, 2);  // the report checked below says whether they came
  std::vector<pid_t> nodes;
  for (const char* n : {"sim_bridge", "actor_driver", "reward_monitor", "baseline_policy"})
    for (pid_t p : children_named(run.pid(), n)) nodes.push_back(p);
  ASSERT_EQ(nodes.size(), 4u);
  run.signal(SIGINT);
  const auto st = run.wait_for(60s);
  ASSERT_TRUE(st.has_value()) << "the run did not stop on SIGINT";
  EXPECT_EQ(st->code, 130) << st->describe();
  for (pid_t p : nodes) EXPECT_NE(::kill(p, 0), 0) << "node " << p << " outlived the orchestrator";
  const auto mapped = mapped_segments();
  // A segment's "_el" lock file is mapped by no one: it goes with its segment.
  const auto live = [&](const std::string& s) {
    const bool lock = s.size() > 3 && s.compare(s.size() - 3, 3, "_el") == 0;
    return mapped.count(lock ? s.substr(0, s.size() - 3) : s) > 0;
  };
  std::vector<std::string> left;
  for (const auto& s : participant_segments())
    if (!before.count(s) && !live(s)) left.push_back(s);
  EXPECT_TRUE(left.empty()) << left.size() << " shared-memory segments left, e.g. " << left.front();
  // The report covers exactly the episodes on disk.
  const auto csv = follow::reward::read_episode_csv((dir_ / "episodes.csv").string());
  EXPECT_TRUE(csv.problems.empty());
  EXPECT_GE(csv.episodes.size(), 2u);
  EXPECT_NE(slurp(dir_ / "report.md").find("| test_base_square | " + std::to_string(csv.episodes.size()) + " |"),
            std::string::npos)
      << slurp(dir_ / "report.md");
}

// The Fast DDS participant segments' files in /dev/shm that `pid` holds open: a participant
// keeps its segment's "_el" lock open (and locked) while it lives.
std::set<std::string> segment_files_of(pid_t pid) {
  std::set<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(fs::path("/proc") / std::to_string(pid) / "fd", ec), end; !ec && it != end;
       it.increment(ec)) {
    std::error_code link_ec;
    const fs::path target = fs::read_symlink(it->path(), link_ec);
    const std::string n = target.filename().string();
    if (!link_ec && target.parent_path() == kShm && participant_file(n)) out.insert(n);
  }
  return out;
}

TEST_F(Orchestrator, WhatAKilledRunLeftInSharedMemoryIsGoneOnceTheNextRunStarts) {
  // A run killed by SIGKILL cleans nothing: its nodes stop (their parent died) and unlink
  // their own files, but the orchestrator's own participant leaves its files behind.
  const auto started = std::chrono::steady_clock::now();
  auto killed = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "50", "--out",
                       (dir_ / "killed").string()});
  ASSERT_TRUE(episodes_within_60s(dir_ / "killed", 1));
  const auto held = segment_files_of(killed.pid());
  ASSERT_FALSE(held.empty()) << "the orchestrator holds no Fast DDS segment in " << kShm;
  killed.signal(SIGKILL);
  ASSERT_TRUE(killed.wait_for(10s).has_value());
  // A lock file younger than 10 s may be a participant being made: the cleanup leaves it.
  std::this_thread::sleep_until(started + 12s);
  // The next run removes them as it starts, not only as it ends. (Another run beside the
  // test may have removed them already: that can only make them gone sooner.)
  auto next = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "50", "--out",
                     (dir_ / "next").string()});
  ASSERT_TRUE(episodes_within_60s(dir_ / "next", 1));
  std::vector<std::string> left;
  for (const auto& f : held)
    if (fs::exists(kShm / f)) left.push_back(f);
  next.signal(SIGINT);
  const auto st = next.wait_for(60s);
  ASSERT_TRUE(st.has_value()) << "the run did not stop on SIGINT";
  EXPECT_EQ(st->code, 130) << st->describe();
  EXPECT_TRUE(left.empty()) << left.size() << " of the killed run's " << held.size()
                            << " files still in /dev/shm while the next run ran, e.g. " << left.front();
}

// Watched in real time, the first environment's clock is the global /clock that rviz2 with
// use_sim_time reads, and it advances with the episode; in lockstep nobody writes /clock.
TEST_F(Orchestrator, RealTimeRunsPublishTheGlobalClockAndLockstepRunsDoNot) {
  const int domain = 140 + static_cast<int>((getpid() + 7) % 80);
  follow::dds::ParticipantOptions po;
  po.name = "clock_listener";
  po.domain_id = domain;
  po.localhost_only = true;
  follow::dds::Participant listener(po);
  auto clock = listener.make_reader<rosgraph_msgs::msg::ClockPubSubType>("/clock", follow::dds::QosPreset::kClock);
  auto run = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "1", "--realtime", "10", "--out",
                    (dir_ / "realtime").string()},
                   domain);
  std::int64_t first = -1, last = -1;
  rosgraph_msgs::msg::Clock c;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!run.poll() && std::chrono::steady_clock::now() < deadline) {
    clock.wait_for_data(100ms);
    while (clock.take(c)) {
      const std::int64_t t = follow::node::to_ns(c.clock());
      if (first < 0) first = t;
      last = t;
    }
  }
  const auto st = run.wait_for(60s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish");
  EXPECT_GE(first, 0) << "no /clock during a real-time run";
  // In real time the robot does not wait for late actions, so on a loaded machine even the
  // oracle can lose the person early. The clock must span the episode that was run, however
  // long it was: 0.5 s a step, of which the listener, discovering the writer late, may miss
  // the first part.
  const auto csv = follow::reward::read_episode_csv((dir_ / "realtime" / "episodes.csv").string());
  ASSERT_EQ(csv.episodes.size(), 1u);
  const int length = csv.episodes.front().length;
  EXPECT_GE(length, 10) << "the real-time episode ended at once";
  EXPECT_GE(last - first, static_cast<std::int64_t>(length) * 200'000'000LL)
      << "the clock should run through most of the " << length << "-step episode";
  // Lockstep: no writer on /clock at all.
  auto lockstep = start({"eval", "test_base_square", "--policy", "oracle", "--episodes", "1", "--out",
                         (dir_ / "lockstep").string()},
                        domain);
  int writers = 0;
  while (!lockstep.poll()) {
    writers = std::max(writers, clock.matched());
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(writers, 0);
}

TEST_F(Orchestrator, PlainEvalRunsTheShippedPolicyOnThePapersFiveTests) {
  auto run = start({"eval", "--episodes", "1", "--envs", "2", "--out", dir_.string()});
  const auto st = run.wait_for(280s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish");
  const std::string report = slurp(dir_ / "report.md");
  const std::map<std::string, std::string> paper = {{"test_base_square", "0.28"}, {"test_rotated_rectangle", "0.38"},
                                                    {"test_trapezoid", "0.46"},   {"test_eight", "0.51"},
                                                    {"test_irregular_room", "0.59"}};
  for (const auto& [test, rate] : paper) {
    SCOPED_TRACE(test);
    EXPECT_EQ(follow::reward::read_episode_csv((dir_ / test / "episodes.csv").string()).episodes.size(), 1u);
    EXPECT_NE(slurp(dir_ / test / "config.json").find("\"policy\":\"imitation:follow_a2c.pt\""), std::string::npos);
    const auto row = report.find("| " + test + " | 1 |");
    ASSERT_NE(row, std::string::npos) << report;
    EXPECT_NE(report.substr(row, report.find('\n', row) - row).find("| " + rate + " |"), std::string::npos) << report;
  }
  EXPECT_NE(report.find("All tests: 5 episodes"), std::string::npos) << report;
  EXPECT_EQ(slurp(dir_ / "summary.json").front(), '[');
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "suite.png"));
}

// Held-out procedural worlds through the graph: the oracle follows them as the
// generator's in-process check said it would (the suite's oracle failure rate is at most
// 0.05 by construction), and the generalization suite runs and reports every protocol.
TEST_F(Orchestrator, TheOracleFollowsHeldOutWorldsThroughTheGraphAsTheirCheckSays) {
  const fs::path worlds = dir_ / "worlds", runs = dir_ / "runs";
  follow::proc::Child gen({FOLLOW_SCENARIOS, "generate", "rooms-v1", "--split", "test", "--count", "3", "--out",
                           worlds.string()});
  const auto g = gen.wait_for(120s);
  ASSERT_TRUE(g && g->ok()) << (g ? g->describe() : "did not finish");
  std::vector<std::string> args = {"eval"};
  int allowed = 0;  // failures the check saw in its 10 episodes, of which the suite runs the first 4
  for (const char* s : {"rooms-v1-20000", "rooms-v1-20001", "rooms-v1-20002"}) {
    args.push_back((worlds / (std::string(s) + ".yaml")).string());
    const std::string check = slurp(worlds / (std::string(s) + ".check.json"));
    const std::string key = "\"successes\": ";
    const auto at = check.find(key);
    ASSERT_NE(at, std::string::npos) << check;
    allowed += 10 - std::stoi(check.substr(at + key.size()));
  }
  for (const char* a : {"--policy", "oracle", "--envs", "2", "--out"}) args.push_back(a);
  args.push_back(runs.string());
  auto run = start(args);
  const auto st = run.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish");
  int episodes = 0, failures = 0;
  for (const char* s : {"rooms-v1-20000", "rooms-v1-20001", "rooms-v1-20002"}) {
    for (const auto& e : follow::reward::read_episode_csv((runs / s / "episodes.csv").string()).episodes) {
      ++episodes;
      failures += e.failed ? 1 : 0;
    }
  }
  EXPECT_EQ(episodes, 12);
  EXPECT_LE(failures, allowed) << "the graph's oracle failed more than the generator's check";
  EXPECT_LE(failures, 0.05 * episodes);
}

TEST_F(Orchestrator, TheGeneralizationSuiteRunsEveryProtocolAndReportsThemSideBySide) {
  auto run = start({"eval", "generalization", "--worlds", "1", "--episodes", "1", "--policy", "oracle", "--envs", "1",
                    "--out", dir_.string()});
  const auto st = run.wait_for(280s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish");
  const std::string report = slurp(dir_ / "report.md");
  for (const char* part : {"## Held-out worlds: 1 worlds of rooms-v1 test split", "### By room", "### By path",
                           "## The paper's five tests, fresh seeds", "robot speed and action duration varied",
                           "| test_trapezoid | 1 | 0.46 |", "| all five | 5 | - |"})
    EXPECT_NE(report.find(part), std::string::npos) << part << "\n" << report;
  EXPECT_TRUE(fs::exists(dir_ / "worlds" / "rooms-v1-20000.world"));
  const std::string varied = slurp(dir_ / "test_eight-varied" / "config.json");
  EXPECT_NE(varied.find("test_eight-varied.yaml"), std::string::npos) << varied;
  EXPECT_NE(slurp(dir_ / "variants" / "test_eight-fresh.yaml").find("seed: 104001"), std::string::npos);
  // The report rebuilds from the folder, and two suites compare side by side.
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  follow::proc::Child again({ORCHESTRATOR, "report", dir_.string(), dir_.string()}, o);
  const std::string both = again.read_output(60s);
  const auto r = again.wait_for(60s);
  ASSERT_TRUE(r && r->ok()) << (r ? r->describe() : "did not finish");
  EXPECT_NE(both.find("| test | episodes | paper | oracle | oracle |"), std::string::npos) << both;
}

// A sampled evaluation draws each episode's actions from a stream of its own, seeded from
// the run's seed and the episode: another seed gives other episodes, the same seed the same
// ones, and an episode is the same whichever environment runs it and beside how many others.
TEST_F(Orchestrator, SampledEvaluationIsSeededPerEpisodeWhateverRunsBesideIt) {
  auto sampled = [&](const std::string& name, int seed, int envs) {
    const fs::path out = dir_ / name;
    auto run = start({"eval", "test_base_square", "--sample", "--episodes", "3", "--envs", std::to_string(envs), "--seed",
                      std::to_string(seed), "--out", out.string()});
    const auto st = run.wait_for(240s);
    EXPECT_TRUE(st && st->ok()) << name << ": " << (st ? st->describe() : "did not finish");
    return follow::node::read_episode_log((out / "actions.jsonl").string());
  };
  const auto one = sampled("seed1", 1, 1), again = sampled("seed1-again", 1, 1), beside = sampled("seed1-envs3", 1, 3),
             other = sampled("seed2", 2, 1);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(beside.size(), 3u);
  ASSERT_EQ(other.size(), 3u);
  int differ = 0;
  for (const auto& [episode, r] : one) {
    EXPECT_EQ(again.at(episode).actions, r.actions) << "episode " << episode << " did not repeat itself";
    EXPECT_EQ(again.at(episode).observation_hash, r.observation_hash) << "episode " << episode;
    EXPECT_EQ(beside.at(episode).actions, r.actions) << "episode " << episode << " changed with 3 environments";
    EXPECT_EQ(beside.at(episode).observation_hash, r.observation_hash) << "episode " << episode;
    differ += other.at(episode).actions != r.actions;
  }
  EXPECT_EQ(differ, 3) << "seed 2 repeated seed 1's actions";
}

TEST_F(Orchestrator, BadInputFailsBeforeAnythingIsSpawned) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"eval", "no_such_scenario", "--out", dir_.string()},
        std::vector<std::string>{"eval", "test_base_square", "--episodes", "0", "--out", dir_.string()},
        std::vector<std::string>{"eval", "test_base_square", "--policy", "clairvoyant", "--out", dir_.string()},
        std::vector<std::string>{"eval", "test_base_square", "--envs", "65", "--out", dir_.string()},
        std::vector<std::string>{"eval", "test_base_square", "--policy", "random", "--oracle-lead", "0.5", "--out", dir_.string()},
        std::vector<std::string>{"exits", "/nonexistent/run"},
        std::vector<std::string>{"eval", "test_base_square", "no_such_scenario", "--out", dir_.string()},
        std::vector<std::string>{"train", "--resume", "/nonexistent/latest.pt", "--out", dir_.string()},
        std::vector<std::string>{"train", "train_base_square", "train_l_room_both_ways", "--allow-lookalikes", "--envs", "1", "--out",
                                 dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--teacher-coef", "1", "--teacher-decay", "200", "100", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--teacher-decay", "100", "200", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--safe-teacher", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--teacher-drive", "0.5", "1000", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--teacher-coef", "1", "--teacher-drive", "1.5", "1000", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--pg-coef", "0", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "paper", "--teacher-lead", "0.5", "--out", dir_.string()},
        std::vector<std::string>{"train", "--train-worlds", "3", "--pg-coef", "0", "--out", dir_.string()},
        std::vector<std::string>{"train", "--recipe", "no_such_recipe", "--out", dir_.string()},
        std::vector<std::string>{"train", "train_randomized_turns", "--out", dir_.string()},
        std::vector<std::string>{"eval", "generalization", "test_base_square", "--out", dir_.string()},
        std::vector<std::string>{"eval", "generalization", "--family", "no_such_family", "--out", dir_.string()}}) {
    auto run = start(args);
    const auto status = run.wait_for(20s);
    ASSERT_TRUE(status.has_value());
    EXPECT_NE(status->code, 0) << args[1];
    EXPECT_TRUE(children_named(run.pid(), "sim_bridge").empty());
    EXPECT_FALSE(fs::exists(dir_)) << "a run directory was made for bad input";
  }
}

}  // namespace
