// orchestrator: the command users type, in place of roslaunch. It spawns the nodes of an
// environment, gives the run its own DDS domain, sequences episodes (RESET, acknowledged,
// START, wait for the episode's metrics), restarts a node that dies or stops answering and
// runs the interrupted episode again, and leaves a run directory behind.
//
//   orchestrator scenarios
//   orchestrator eval [SCENARIO] [--policy oracle|random] [--episodes N] [--envs N] [--seed S] [--out DIR]
//   orchestrator train [SCENARIO] [--episodes N] [--steps S] [--envs N] [--resume CHECKPOINT] ...
//   orchestrator demo [SCENARIO] [--policy P] [--realtime 1]
//   orchestrator replay RUN_DIR
//   orchestrator bench [--episodes 8] [--envs 1,2,4]
//   orchestrator report RUN_DIR
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "actor_driver/script_player.hpp"
#include "follow_dds/domain.hpp"
#include "follow_dds/participant.hpp"
#include "follow_dds/process.hpp"
#include "follow_dds/topics.hpp"
#include "follow_dds/waiter.hpp"
#include "follow_msgs/msg/EpisodeControlPubSubTypes.h"
#include "follow_msgs/msg/EpisodeMetricsPubSubTypes.h"
#include "follow_msgs/msg/NodeStatusPubSubTypes.h"
#include "follow_node/env_link.hpp"
#include "follow_node/shutdown.hpp"
#include "follow_scenario/procedural.hpp"
#include "follow_scenario/scenario.hpp"
#include "orchestrator/graph.hpp"
#include "orchestrator/plots.hpp"
#include "orchestrator/procedural.hpp"
#include "orchestrator/report.hpp"
#include "reward_monitor/episode_csv.hpp"
#include "sim_bridge/robot_model.hpp"

namespace {

namespace fs = std::filesystem;
namespace dds = follow::dds;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
namespace C = follow_msgs::msg::EpisodeControl_Constants;

[[noreturn]] void die(const std::string& what) {
  std::fprintf(stderr, "orchestrator: %s\n", what.c_str());
  std::exit(2);
}

// A node executable: beside ours in colcon's isolated install, else on PATH.
std::string find_executable(const std::string& package, const std::string& name) {
  const fs::path sibling = fs::path(follow::proc::executable_dir()) / ".." / ".." / package / "bin" / name;
  if (access(sibling.c_str(), X_OK) == 0) return fs::weakly_canonical(sibling).string();
  if (const char* path = std::getenv("PATH")) {
    std::stringstream s(path);
    std::string dir;
    while (std::getline(s, dir, ':'))
      if (access((fs::path(dir) / name).c_str(), X_OK) == 0) return (fs::path(dir) / name).string();
  }
  die("cannot find the node executable '" + name + "' (build the workspace and source install/setup.bash)");
}

// An attempt the orchestrator gave up on can still have reached the CSV (the episode ended
// as a node died): the latest attempt of each episode is the one that counts.
std::vector<follow::reward::EpisodeMetrics> latest_attempts(const std::vector<follow::reward::EpisodeMetrics>& all) {
  std::map<std::uint32_t, follow::reward::EpisodeMetrics> latest;
  for (const auto& e : all) {
    auto it = latest.find(e.id.episode);
    if (it == latest.end() || e.id.attempt >= it->second.id.attempt) latest[e.id.episode] = e;
  }
  std::vector<follow::reward::EpisodeMetrics> episodes;
  for (const auto& [index, e] : latest) episodes.push_back(e);
  return episodes;
}

// A DDS domain of our own: ROS_DOMAIN_ID when the user set it, else the first id in
// 100..199 whose lock file no other run holds (held until this process exits).
int claim_domain() {
  if (const char* env = std::getenv("ROS_DOMAIN_ID"); env != nullptr && *env != '\0')
    return dds::parse_domain_id(env, "ROS_DOMAIN_ID");
  for (int id = 100; id < 200; ++id) {
    const std::string lock = "/tmp/follow_domain_" + std::to_string(id) + ".lock";
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0) return id;  // fd stays open: the lock is ours
    if (fd >= 0) ::close(fd);
  }
  die("no free DDS domain in 100..199 (more than 100 runs at once?); set ROS_DOMAIN_ID");
}

// The last non-empty line of a log file (what a node said as it died).
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last.empty() ? "nothing in its log" : last;
}

std::string git_revision() {
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  try {
    follow::proc::Child git({"git", "-C", FOLLOW_SOURCE_DIR, "rev-parse", "--short", "HEAD"}, o);
    std::string out = git.read_output(5s);
    git.wait_for(5s);
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out.empty() ? "unknown" : out;
  } catch (const std::exception&) {
    return "unknown";
  }
}

// The policy file a2c_agent installs, trained by the command in docs/results.md.
constexpr const char* kShippedPolicy = "follow_a2c.pt";

std::string read_text(const fs::path& file);
std::string shipped_policy();
int run_bench(int episodes, const std::string& env_list, long train_steps, const fs::path& out);
std::string json_string(const std::string& s, const std::string& key, const fs::path& file);

// The five tests of the paper, in its order.
constexpr const char* kPaperTests[] = {"test_base_square", "test_rotated_rectangle", "test_trapezoid", "test_eight",
                                       "test_irregular_room"};

// A node process: an environment's own (sim_bridge, actor_driver, reward_monitor) or the
// policy, which serves every environment.
struct Proc {
  std::string name;  // as it reports itself in NodeStatus
  std::string log;   // its log file, in the run directory's logs/
  std::vector<std::string> argv;
  std::unique_ptr<follow::proc::Child> child;
  int restarts = 0;
};

// "sim_bridge and policy".
std::string names_of(const std::vector<Proc*>& procs) {
  std::string names;
  for (const Proc* p : procs) names += (names.empty() ? "" : " and ") + p->name;
  return names;
}

// What one environment hears of one node: its heartbeats on that environment's status topic.
struct View {
  Proc* proc = nullptr;
  bool heard = false;              // a heartbeat from this process (this pid), its readers connected
  bool reset_done = false;         // it handled a RESET (resets_handled > 0)...
  std::uint32_t episode = 0;       // ...for this episode and attempt
  std::uint32_t attempt = 0;
  std::uint32_t step = 0;          // steps of its current episode, as last reported
  std::vector<follow::orchestrator::Endpoint> endpoints;  // as last reported
  Clock::time_point last_heartbeat = Clock::now();
  explicit View(Proc* p) : proc(p) {}
};

// `flag value` at the end of a command line, in place of any earlier value of `flag`.
void set_option(std::vector<std::string>& argv, const std::string& flag, const std::string& value) {
  if (auto it = std::find(argv.begin(), argv.end(), flag); it != argv.end()) argv.erase(it, it + 2);
  argv.insert(argv.end(), {flag, value});
}

enum class Phase { kIdle, kResetting, kRunning };

struct Env {
  std::string ns;
  const follow::scenario::Scenario* scenario = nullptr;  // what its sim_bridge and actor_driver run
  std::vector<View> views;
  std::optional<dds::Writer<follow_msgs::msg::EpisodeControlPubSubType>> control;
  std::optional<dds::Reader<follow_msgs::msg::NodeStatusPubSubType>> status;
  std::optional<dds::Reader<follow_msgs::msg::EpisodeMetricsPubSubType>> metrics;
  Phase phase = Phase::kIdle;
  std::uint32_t episode = 0;
  std::uint32_t attempt = 0;
  Clock::time_point resend{};
  // The running episode's progress (the steps its nodes report) and when it last changed.
  std::uint64_t progress = 0;
  Clock::time_point progress_at{};
  Clock::time_point reset_since{};  // when the RESET of this episode and attempt was first sent
  int stalls = 0;                   // attempts of this episode that stalled
};

// Attempts of one episode that stall before the environment's nodes are restarted.
constexpr int kStallsBeforeRestart = 3;

struct Settings {
  std::string policy;
  int episodes = 1;
  int envs = 1;
  std::uint64_t seed = 0;
  fs::path dir;
  int domain = 0;
  double heartbeat_timeout = 10.0;
  double stall_timeout = 60.0;  // s a running episode may go without a step before it runs again
  // train: the learner is the policy; episodes are handed out until the budget is spent
  bool train = false;
  long step_budget = 0;        // 0: episodes alone
  std::string policy_file;     // eval with a learned policy
  std::vector<std::string> agent_args;
  std::uint32_t first_episode = 0;  // a resumed training goes on counting
  std::string replay_actions;       // replay: the episode log to play
  double realtime = 0.0;            // > 0: sim_bridge steps on its own at this real-time factor
};

// Environment k of a mix of scenarios runs the (k mod n)th.
const follow::scenario::Scenario* scenario_of_env(const std::vector<const follow::scenario::Scenario*>& mix, int k) {
  return mix[static_cast<std::size_t>(k) % mix.size()];
}

// The world file of each of `envs` environments of a mix, comma-separated, in order.
std::string world_files(const std::vector<const follow::scenario::Scenario*>& mix, int envs) {
  std::string worlds;
  for (int k = 0; k < envs; ++k) worlds += (k ? "," : "") + scenario_of_env(mix, k)->world.file;
  return worlds;
}

class Run {
 public:
  /// A run of one scenario, or a training run of several (a mix): environment k runs
  /// scenarios[k % n]; they share the first one's reward, termination and control period.
  Run(std::vector<const follow::scenario::Scenario*> scenarios, Settings settings)
      : scenarios_(std::move(scenarios)), scenario_(*scenarios_.front()), name_(mix_name(scenarios_)),
        settings_(std::move(settings)), dir_(settings_.dir), policy_(settings_.policy) {}

  /// "a+b" for a mix, the scenario's own name alone.
  static std::string mix_name(const std::vector<const follow::scenario::Scenario*>& scenarios) {
    std::string n;
    for (const auto* s : scenarios) n += (n.empty() ? "" : "+") + s->name;
    return n;
  }

  int execute() {
    fs::create_directories(dir_ / "logs");
    write_config();
    log_.open(dir_ / "run_log.jsonl", std::ios::app);
    dds::ParticipantOptions o;
    o.name = "orchestrator";
    o.domain_id = settings_.domain;
    participant_ = std::make_unique<dds::Participant>(o);
    define_nodes();
    for (auto& p : procs_) spawn(*p);
    wait_for_nodes();

    t0_ = Clock::now();
    int next = 0;
    // Evaluation runs exactly its episodes. Training keeps every environment busy (the
    // learner steps all of them together) until the budget is spent; the episodes then in
    // progress are dropped.
    auto budget_spent = [&] {
      return static_cast<int>(done_.size()) >= settings_.episodes ||
             (settings_.step_budget > 0 && steps_ >= settings_.step_budget);
    };
    while (!budget_spent() && !follow::node::shutdown_requested()) {
      for (auto& env : envs_) drain_status(env);
      check_nodes();
      check_stalls();
      for (auto& env : envs_) {
        if (env.phase == Phase::kIdle && (settings_.train || next < settings_.episodes)) {
          env.episode = settings_.first_episode + static_cast<std::uint32_t>(next++);
          env.attempt = 0;
          env.stalls = 0;
          begin_reset(env);
        }
        if (env.phase == Phase::kResetting) advance_reset(env);
        if (env.phase == Phase::kRunning) collect_metrics(env);
      }
      waiter_.wait(20ms);
    }
    std::fprintf(stderr, "\n");
    const double seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    std::ofstream(dir_ / "throughput.json") << "{\"envs\":" << settings_.envs << ",\"episodes\":" << done_.size()
                                            << ",\"steps\":" << steps_ << ",\"seconds\":" << seconds
                                            << ",\"steps_per_second\":" << (seconds > 0 ? steps_ / seconds : 0.0)
                                            << "}\n";
    stop_all();
    const bool interrupted = follow::node::shutdown_requested();
    summary_ = summarise_run(dir_, name_, policy_, retried_);
    return interrupted ? 130 : 0;
  }

  /// What execute() reported: the run's Table 5/6 figures.
  const follow::orchestrator::RunSummary& summary() const { return summary_; }

 private:
  void define_nodes() {
    // The field of view the URDF gives the camera, for the judge and the vision follower.
    const std::string hfov_deg =
        std::to_string(follow::sim::load_robot_model(FOLLOW_DEFAULT_URDF).camera.horizontal_fov * 180.0 / M_PI);
    const auto& r = scenario_.reward;
    const auto& t = scenario_.termination;
    const std::vector<std::string> domain = {"--domain", std::to_string(settings_.domain)};
    auto add = [&](const std::string& name, const std::string& log, std::vector<std::string> argv) {
      argv.insert(argv.end(), domain.begin(), domain.end());
      auto p = std::make_unique<Proc>();
      p->name = name;
      p->log = (dir_ / "logs" / (log + ".log")).string();
      p->argv = std::move(argv);
      procs_.push_back(std::move(p));
      return procs_.back().get();
    };
    std::string all_namespaces;
    for (int k = 0; k < settings_.envs; ++k) {
      const std::string ns = "/env" + std::to_string(k);
      const std::string tag = settings_.envs == 1 ? "" : "_env" + std::to_string(k);
      all_namespaces += (k ? "," : "") + ns;
      Env env;
      env.ns = ns;
      env.scenario = scenario_of_env(scenarios_, k);
      std::vector<std::string> judge = {find_executable("reward_monitor", "reward_monitor"),
                                        "--namespace", ns,
                                        "--csv", (dir_ / "episodes.csv").string(),
                                        "--A", std::to_string(r.A), "--B", std::to_string(r.B),
                                        "--C", std::to_string(r.C), "--d", std::to_string(r.d),
                                        "--alpha", r.alpha,
                                        "--lost-distance", std::to_string(t.lost_distance),
                                        "--lost-steps", std::to_string(t.lost_steps),
                                        "--max-steps", std::to_string(t.max_steps), "--hfov-deg", hfov_deg};
      if (!t.collisions) judge.push_back("--no-collision-failure");
      std::vector<std::string> sim = {find_executable("sim_bridge", "sim_bridge"), env.scenario->file, "--namespace", ns};
      if (settings_.realtime > 0) sim.insert(sim.end(), {"--realtime", std::to_string(settings_.realtime)});
      for (Proc* p : {add("sim_bridge", "sim_bridge" + tag, sim),
                      add("actor_driver", "actor_driver" + tag,
                          {find_executable("actor_driver", "actor_driver"), env.scenario->file, "--namespace", ns}),
                      add("reward_monitor", "reward_monitor" + tag, judge)}) {
        env.views.push_back(View(p));
      }
      env.control.emplace(participant_->make_writer<follow_msgs::msg::EpisodeControlPubSubType>(
          ns + "/" + follow::topics::kEpisodeControl, dds::QosPreset::kDefault));
      env.status.emplace(participant_->make_reader<follow_msgs::msg::NodeStatusPubSubType>(
          ns + "/" + follow::topics::kNodeStatus, dds::QosPreset::kDefault, 256));
      env.metrics.emplace(participant_->make_reader<follow_msgs::msg::EpisodeMetricsPubSubType>(
          ns + "/" + follow::topics::kEpisodeMetrics, dds::QosPreset::kDefault, 64));
      envs_.push_back(std::move(env));
    }
    std::vector<std::string> policy_argv;
    if (settings_.train) {
      policy_argv = {find_executable("a2c_agent", "a2c_agent"), "--mode", "train", "--out", (dir_ / "agent").string(),
                     "--seed", std::to_string(settings_.seed)};
    } else if (!settings_.replay_actions.empty()) {
      policy_argv = {find_executable("orchestrator", "baseline_policy"), "--kind", "replay", "--actions",
                     settings_.replay_actions};
    } else if (!settings_.policy_file.empty()) {
      policy_argv = {find_executable("a2c_agent", "a2c_agent"), "--mode", "eval", "--policy", settings_.policy_file};
    } else {
      policy_argv = {find_executable("orchestrator", "baseline_policy"), "--kind", policy_, "--hfov-deg", hfov_deg};
      if (policy_ == "safe-oracle")
        policy_argv.insert(policy_argv.end(), {"--world", world_files(scenarios_, settings_.envs)});
    }
    policy_argv.insert(policy_argv.end(), settings_.agent_args.begin(), settings_.agent_args.end());
    policy_argv.insert(policy_argv.end(),
                       {"--episode-log", (dir_ / "actions.jsonl").string(), "--namespace", all_namespaces});
    Proc* policy = add("policy", "policy", policy_argv);
    for (auto& env : envs_) {
      env.views.push_back(View(policy));
      waiter_.add(*env.status);
      waiter_.add(*env.metrics);
    }
  }

  void spawn(Proc& p) {
    follow::proc::SpawnOptions o;
    o.env = {"LP_NUM_THREADS=0", "FOLLOW_PARENT_PID=" + std::to_string(getpid())};
    // LibTorch's OpenMP threads otherwise spin for a while after each parallel region,
    // taking a core from the simulation of the environments the learner is waiting for.
    if (!std::getenv("OMP_WAIT_POLICY")) o.env.push_back("OMP_WAIT_POLICY=PASSIVE");
    o.log_file = p.log;
    p.child = std::make_unique<follow::proc::Child>(p.argv, o);
    for (auto& env : envs_)
      for (auto& v : env.views)
        if (v.proc == &p) v = View(&p);
  }

  void drain_status(Env& env) {
    follow_msgs::msg::NodeStatus s;
    while (env.status->take(s)) {
      for (auto& v : env.views) {
        if (v.proc->name != s.node() || !v.proc->child || static_cast<pid_t>(s.pid()) != v.proc->child->pid())
          continue;
        v.last_heartbeat = Clock::now();
        v.heard = s.connected();
        v.reset_done = s.resets_handled() > 0;
        v.episode = s.episode();
        v.attempt = s.attempt();
        v.step = s.step();
        v.endpoints.clear();
        for (const auto& e : s.endpoints())
          v.endpoints.push_back({e.topic(), e.writer(), static_cast<int>(e.matched())});
      }
    }
  }

  std::vector<follow::orchestrator::NodeEndpoints> graph() const {
    std::vector<follow::orchestrator::NodeEndpoints> g;
    for (const auto& env : envs_)
      for (const auto& v : env.views) g.push_back({v.proc->name, v.endpoints});
    return g;
  }

  // Every node up, its own readers connected, and every reader/writer pair of the graph
  // matched from both sides (a first observation written before that would be lost).
  void wait_for_nodes() {
    const auto deadline = Clock::now() + 60s;
    for (;;) {
      std::vector<std::string> missing;
      for (auto& env : envs_) {
        drain_status(env);
        for (auto& v : env.views) {
          if (auto st = v.proc->child->poll())
            die(v.proc->name + " " + st->describe() + " at start: " + last_line(v.proc->log) + " (see " +
                v.proc->log + ")");
          if (!v.heard) missing.push_back(v.proc->name + " in " + env.ns + " (no heartbeat, or its readers not connected)");
        }
      }
      if (missing.empty()) missing = follow::orchestrator::unmatched_endpoints(graph());
      if (missing.empty()) break;
      if (Clock::now() > deadline) {
        std::string what;
        for (const auto& m : missing) what += (what.empty() ? "" : "; ") + m;
        die("the graph did not connect within 60 s: " + what);
      }
      if (follow::node::shutdown_requested()) return;
      waiter_.wait(50ms);
    }
    for (auto& env : envs_) env.control->wait_for_matched(static_cast<int>(env.views.size()), 30s);
  }

  // A node that died or went silent. The episodes it was part of are lost and run again as
  // their next attempt; the node alone is restarted, once every survivor has dropped the
  // dead process's endpoints (its DDS lease): until then the survivors would count the dead
  // endpoints as matched and the graph would look connected before it is.
  void check_nodes() {
    for (auto& p : procs_) {
      std::string why;
      if (auto st = p->child->poll()) {
        why = st->describe();
      } else {
        Clock::time_point last = Clock::time_point::min();
        for (const auto& env : envs_)
          for (const auto& v : env.views)
            if (v.proc == p.get()) last = std::max(last, v.last_heartbeat);
        if (Clock::now() - last > std::chrono::duration<double>(settings_.heartbeat_timeout)) {
          why = "no heartbeat for " + std::to_string(settings_.heartbeat_timeout) + " s";
          p->child->signal(SIGKILL);
          p->child->wait_for(5s);
        }
      }
      if (!why.empty()) restart(*p, why);
    }
  }

  void restart(Proc& p, const std::string& why) { restart(std::vector<Proc*>{&p}, why); }

  // Several dead (or killed) nodes at once: each episode any of them was part of runs again
  // once, and the graph is mended once.
  void restart(const std::vector<Proc*>& dead, const std::string& why) {
    const std::string names = names_of(dead);
    bool interrupted = false;
    for (auto& env : envs_) {
      if (env.phase == Phase::kIdle) continue;
      bool involved = false;
      for (const auto& v : env.views) involved = involved || std::find(dead.begin(), dead.end(), v.proc) != dead.end();
      if (!involved) continue;
      std::fprintf(stderr, "\norchestrator: %s %s during episode %u (attempt %u) in %s: restarting, the episode runs again\n",
                   names.c_str(), why.c_str(), env.episode, env.attempt, env.ns.c_str());
      run_again(env, names, why);
      interrupted = true;
    }
    if (!interrupted) {  // between episodes: nothing to run again, but the restart is on record
      std::fprintf(stderr, "\norchestrator: %s %s between episodes: restarting\n", names.c_str(), why.c_str());
      log_ << "{\"event\":\"restart\",\"node\":\"" << names << "\",\"reason\":\"" << why << "\"}\n" << std::flush;
    }
    for (Proc* p : dead) {
      if (++p->restarts > 5) die(p->name + " failed more than 5 times; see " + p->log);
      const fs::path checkpoint = dir_ / "agent" / "latest.pt";
      if (settings_.train && p == procs_.back().get() && fs::exists(checkpoint)) {
        // A learner goes on from its last checkpoint: at most the episodes since are lost.
        set_option(p->argv, "--resume", checkpoint.string());
      }
      // A restarted node talks UDP only. Over shared memory, a node frozen past its lease
      // and then restarted sometimes heard no RESET again, however often it was restarted
      // (about 1 run in 6 of the lease-pause test; none in 10 with this). The likely cause:
      // the new process takes its predecessor's participant id, so its port, and Fast DDS
      // 2.9 peers that kept writing into the hung process's port deliver nothing to the new
      // one (as in eProsima/Fast-DDS#5053).
      set_option(p->argv, "--transport", "udp");
      if (p->name == "sim_bridge") {
        // The clock of a new sim_bridge starts 10^8 s (over 3 years of simulated time) past
        // its predecessor's: a survivor still holding a message of the dead process's, stamped
        // with a time the new one would reach again, would pair it with the new one's.
        set_option(p->argv, "--clock-start", std::to_string(100000000LL * p->restarts));
      }
    }
    forget_dead(dead);
    for (Proc* p : dead) spawn(*p);
    wait_for_nodes();
    // Nothing stepped or reset while the graph was being mended: no environment counts that
    // as a stall.
    for (auto& env : envs_) env.progress_at = env.reset_since = Clock::now();
  }

  // Live nodes that no longer do their part: killed, then restarted as dead ones.
  void kill_and_restart(const std::vector<Proc*>& nodes, const std::string& why) {
    for (Proc* p : nodes) {
      p->child->signal(SIGKILL);
      p->child->wait_for(5s);
    }
    restart(nodes, why);
  }

  // A running episode whose nodes are all alive but that has gone stall_timeout without a
  // step (a message lost between processes, say) runs again as its next attempt, as if a
  // node had died; a live node that has not handled an episode's RESET within twice that
  // is restarted. Without these the whole graph would wait for them for ever.
  void check_stalls() {
    const auto now = Clock::now();
    for (auto& env : envs_) {
      if (env.phase == Phase::kResetting &&
          now - env.reset_since > 2 * std::chrono::duration<double>(settings_.stall_timeout)) {
        // A node that still sends heartbeats but has not handled the RESET (sent again every
        // second) within twice the stall timeout is restarted, as if it had died; the episode
        // runs again. (Twice: a node paused by the system for a stall timeout, whose episode
        // was reset meanwhile, gets as long again to catch up.) A silent node is left to the
        // heartbeat timeout.
        for (const auto& v : env.views) {
          if (v.reset_done && v.episode == env.episode && v.attempt == env.attempt) continue;
          if (now - v.last_heartbeat > 2s) continue;
          char why[128];
          std::snprintf(why, sizeof why, "did not handle the RESET within %.0f s (it reports %s)", 2 * settings_.stall_timeout,
                        v.reset_done ? ("episode " + std::to_string(v.episode) + " attempt " + std::to_string(v.attempt)).c_str()
                                     : "no RESET handled");
          kill_and_restart({v.proc}, why);
          return;  // restart() reset every environment it touched
        }
      }
      if (env.phase != Phase::kRunning) continue;
      std::uint64_t progress = 0;
      for (const auto& v : env.views) progress += v.step;
      if (progress != env.progress) {
        env.progress = progress;
        env.progress_at = now;
        continue;
      }
      if (now - env.progress_at < std::chrono::duration<double>(settings_.stall_timeout)) continue;
      // Where each node stands names the one the others wait for.
      std::string why = "no step for " + std::to_string(static_cast<int>(std::lround(settings_.stall_timeout))) + " s (steps:";
      for (const auto& v : env.views) why += " " + v.proc->name + " " + std::to_string(v.step);
      why += ")";
      if (++env.stalls >= kStallsBeforeRestart) {
        // Retries that stall as well: the nodes are alive and handle RESETs, but their
        // messages no longer reach each other (a participant that DDS dropped and found
        // again, say). Every node of the environment is restarted, as if it had died.
        std::vector<Proc*> nodes;  // one view a node
        for (const auto& v : env.views) nodes.push_back(v.proc);
        env.stalls = 0;
        kill_and_restart(nodes, "stalled " + std::to_string(kStallsBeforeRestart) + " times in one episode, " + why);
        return;  // restart() reset every environment it touched
      }
      std::fprintf(stderr, "\norchestrator: episode %u (attempt %u) in %s stalled, %s: it runs again\n", env.episode,
                   env.attempt, env.ns.c_str(), why.c_str());
      run_again(env, "", "stalled, " + why);
    }
  }

  // The episode of `env` is abandoned and runs again as its next attempt, on record in
  // run_log.jsonl with the node that failed (none for a stall) and why.
  void run_again(Env& env, const std::string& node, const std::string& reason) {
    log_ << "{\"event\":\"retry\",\"env\":\"" << env.ns << "\",\"episode\":" << env.episode
         << ",\"attempt\":" << env.attempt << ",\"node\":\"" << node << "\",\"reason\":\"" << reason << "\"}\n"
         << std::flush;
    ++retried_;
    ++env.attempt;
    begin_reset(env);
  }

  // Waits until no survivor counts an endpoint of the dead nodes as matched (or 3 leases
  // passed).
  void forget_dead(const std::vector<Proc*>& dead) {
    const auto is_dead = [&](const Proc* p) { return std::find(dead.begin(), dead.end(), p) != dead.end(); };
    std::map<std::pair<std::string, bool>, int> dead_endpoints;  // (topic, writer) -> count
    std::vector<std::pair<View*, std::vector<follow::orchestrator::Endpoint>>> before;
    for (auto& env : envs_)
      for (auto& v : env.views) {
        if (is_dead(v.proc)) {
          for (const auto& e : v.endpoints) ++dead_endpoints[{e.topic, e.writer}];
        }
      }
    for (auto& env : envs_)
      for (auto& v : env.views)
        if (!is_dead(v.proc)) before.emplace_back(&v, v.endpoints);
    const auto deadline = Clock::now() + 3 * std::chrono::duration<double>(dds::ParticipantOptions{}.lease_seconds);
    for (;;) {
      for (auto& env : envs_) drain_status(env);
      bool gone = true;
      for (const auto& [view, endpoints] : before)
        for (const auto& e : endpoints) {
          const auto it = dead_endpoints.find({e.topic, !e.writer});
          if (it == dead_endpoints.end()) continue;
          int now = e.matched;
          for (const auto& n : view->endpoints)
            if (n.topic == e.topic && n.writer == e.writer) now = n.matched;
          gone = gone && now <= e.matched - it->second;
        }
      if (gone || follow::node::shutdown_requested()) return;
      if (Clock::now() > deadline) {
        // The episodes then started may lose their first messages; a stalled one runs again.
        std::fprintf(stderr, "orchestrator: the other nodes still count %s's old endpoints after %.0f s; restarting anyway\n",
                     names_of(dead).c_str(), 3 * dds::ParticipantOptions{}.lease_seconds);
        return;
      }
      waiter_.wait(50ms);
    }
  }

  void begin_reset(Env& env) {
    env.phase = Phase::kResetting;
    env.resend = env.reset_since = Clock::now();
  }

  // RESET until every node of the environment has handled this episode and attempt (a
  // node that joined late may have missed it: a repeat before START changes nothing), then
  // START.
  void advance_reset(Env& env) {
    follow_msgs::msg::EpisodeControl c;
    c.episode(env.episode);
    c.attempt(env.attempt);
    c.seed(settings_.seed);
    c.scenario(env.scenario->name);
    bool all = true;
    for (const auto& v : env.views) all = all && v.reset_done && v.episode == env.episode && v.attempt == env.attempt;
    if (all) {
      c.command(C::START);
      env.control->write(c);
      env.phase = Phase::kRunning;
      env.progress = 0;
      env.progress_at = Clock::now();
      return;
    }
    if (Clock::now() >= env.resend) {
      c.command(C::RESET);
      env.control->write(c);
      env.resend = Clock::now() + 1s;
    }
  }

  void collect_metrics(Env& env) {
    follow_msgs::msg::EpisodeMetrics m;
    while (env.metrics->take(m)) {
      if (m.episode() != env.episode || m.attempt() != env.attempt) continue;  // an abandoned attempt's
      steps_ += m.length();
      follow::reward::EpisodeMetrics em;
      em.failed = m.failed();
      em.accumulated_reward = m.accumulated_reward();
      em.length = static_cast<int>(m.length());
      done_.push_back(em);
      log_ << "{\"event\":\"episode\",\"env\":\"" << env.ns << "\",\"episode\":" << env.episode
           << ",\"attempt\":" << env.attempt << ",\"length\":" << m.length()
           << ",\"failed\":" << (m.failed() ? "true" : "false") << ",\"accumulated_reward\":" << m.accumulated_reward()
           << "}\n"
           << std::flush;
      env.phase = Phase::kIdle;
      progress();
      return;
    }
  }

  void progress() {
    const double s = std::chrono::duration<double>(Clock::now() - t0_).count();
    const int done = static_cast<int>(done_.size());
    double eta = done > 0 ? s / done * (settings_.episodes - done) : 0;
    if (settings_.step_budget > 0 && steps_ > 0)
      eta = std::min(eta, s / static_cast<double>(steps_) * static_cast<double>(settings_.step_budget - steps_));
    // Training: the failure rate and reward of the last 100 episodes, the learning curve now.
    const std::size_t window = settings_.train ? std::min<std::size_t>(100, done_.size()) : done_.size();
    double reward = 0;
    int failed = 0;
    for (std::size_t i = done_.size() - window; i < done_.size(); ++i) {
      reward += done_[i].accumulated_reward;
      failed += done_[i].failed ? 1 : 0;
    }
    const int n = static_cast<int>(window);
    std::fprintf(stderr, "\r%s %s: episode %d/%d, step %ld%s, mean reward %.1f, failure rate %.2f%s, %.0f steps/s, %d retried, %.0f s left   ",
                 name_.c_str(), policy_.c_str(), done, settings_.episodes, steps_,
                 settings_.step_budget > 0 ? ("/" + std::to_string(settings_.step_budget)).c_str() : "",
                 n ? reward / n : 0.0, n ? static_cast<double>(failed) / n : 0.0,
                 settings_.train ? " (last 100)" : "", s > 0 ? static_cast<double>(steps_) / s : 0.0, retried_, eta);
  }

  void stop_all() {
    follow_msgs::msg::EpisodeControl c;
    c.command(C::STOP);
    for (auto& env : envs_) env.control->write(c);
    // The learner writes its last checkpoint as it stops: give it time.
    for (auto& p : procs_)
      if (p->child) p->child->stop(p->name == "policy" ? 60s : 3s);
  }

  void write_config() {
    std::ofstream o(dir_ / "config.json");
    // A mix: "scenario" is its name, "scenario_file" and "world" the first scenario's (the
    // clip's episode ran in it), "mix" every file in the order environments were dealt.
    o << "{\"scenario\":\"" << name_ << "\",\"scenario_file\":\"" << scenario_.file << "\",\"world\":\""
      << scenario_.world.file << "\",\"policy\":\"" << policy_ << "\",\"episodes\":" << settings_.episodes
      << ",\"envs\":" << settings_.envs << ",\"seed\":" << settings_.seed
      << ",\"control_period\":" << scenario_.control_period << ",\"realtime\":" << settings_.realtime
      << ",\"domain\":" << settings_.domain
      << ",\"reward\":{\"A\":" << scenario_.reward.A << ",\"B\":" << scenario_.reward.B << ",\"C\":"
      << scenario_.reward.C << ",\"d\":" << scenario_.reward.d << ",\"alpha\":\"" << scenario_.reward.alpha
      << "\"},\"termination\":{\"lost_distance\":" << scenario_.termination.lost_distance
      << ",\"lost_steps\":" << scenario_.termination.lost_steps << ",\"max_steps\":" << scenario_.termination.max_steps
      << "},\"mix\":[";
    for (std::size_t i = 0; i < scenarios_.size(); ++i) o << (i ? "," : "") << "\"" << scenarios_[i]->file << "\"";
    o << "],\"agent_args\":[";
    for (std::size_t i = 0; i < settings_.agent_args.size(); ++i)
      o << (i ? "," : "") << "\"" << settings_.agent_args[i] << "\"";
    o << "],\"git_revision\":\"" << git_revision() << "\",\"version\":\"0.1.0\"}\n";
  }

 public:
  // summary.json, report.md and the plots of a run directory, from its CSV; returns the summary.
  // Every episode line of a run's episodes.csv, each problem in it said on stderr.
  static std::vector<follow::reward::EpisodeMetrics> read_episodes(const fs::path& dir) {
    auto csv = follow::reward::read_episode_csv((dir / "episodes.csv").string());
    for (const auto& p : csv.problems) std::fprintf(stderr, "orchestrator: %s\n", p.c_str());
    return std::move(csv.episodes);
  }

  static follow::orchestrator::RunSummary summarise_run(const fs::path& dir, const std::string& scenario,
                                                        const std::string& policy, int retried) {
    const auto all = read_episodes(dir);
    const auto episodes = latest_attempts(all);
    const auto summary = follow::orchestrator::summarise(scenario, policy, episodes, retried);
    std::ofstream(dir / "summary.json") << follow::orchestrator::to_json(summary) << "\n";
    const std::string report = follow::orchestrator::to_markdown(summary, "Run directory: " + dir.string() + ".");
    std::ofstream(dir / "report.md") << report;
    std::printf("%s", report.c_str());
    try {
      write_plots(dir, scenario, policy, all, episodes);
      write_clip(dir);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "orchestrator: %s\n", e.what());  // the report stands without them
    }
    return summary;
  }

  /// A finished run's summary read from its directory, which is left as it is.
  static follow::orchestrator::RunSummary read_summary(const fs::path& dir) {
    const fs::path config = dir / "config.json";
    const std::string text = read_text(config);
    return follow::orchestrator::summarise(json_string(text, "scenario", config), json_string(text, "policy", config),
                                           latest_attempts(read_episodes(dir)),
                                           follow::orchestrator::count_retries((dir / "run_log.jsonl").string()));
  }

  // summarise_run for a run directory on disk, its scenario and policy from its config.json.
  static follow::orchestrator::RunSummary summarise_dir(const fs::path& dir) {
    const fs::path config = dir / "config.json";
    const std::string text = read_text(config);
    return summarise_run(dir, json_string(text, "scenario", config), json_string(text, "policy", config),
                         follow::orchestrator::count_retries((dir / "run_log.jsonl").string()));
  }

  // plots/episodes.png: accumulated reward and length per episode (the paper's Figures
  // 10-14); for a training run also plots/training.png, the curves against environment
  // steps in the order episodes finished (Figure 7).
  static void write_plots(const fs::path& dir, const std::string& scenario, const std::string& policy,
                          const std::vector<follow::reward::EpisodeMetrics>& finished,
                          const std::vector<follow::reward::EpisodeMetrics>& episodes) {
    namespace o = follow::orchestrator;
    fs::create_directories(dir / "plots");
    std::vector<double> index, reward, length;
    for (const auto& e : episodes) {
      index.push_back(e.id.episode);
      reward.push_back(e.accumulated_reward);
      length.push_back(e.length);
    }
    const std::string what = scenario + ", " + policy + ": ";
    o::Series r{"episodes", index, reward};
    r.points = true;
    o::Series l{"episodes", index, length};
    l.points = true;
    o::Series ra{"mean of 10", index, o::moving_average(reward, 10), 214, 39, 40};
    o::Series la{"mean of 10", index, o::moving_average(length, 10), 214, 39, 40};
    o::write_plot((dir / "plots" / "episodes.png").string(),
                  {o::Panel{what + "accumulated reward per episode", "episode", "accumulated reward", {r, ra}},
                   o::Panel{what + "episode length", "episode", "steps", {l, la}}});
    if (!fs::exists(dir / "agent" / "train_log.csv")) return;
    std::vector<double> steps, rew, len, failed;
    double total = 0;
    for (const auto& e : finished) {  // the order they finished in
      total += e.length;
      steps.push_back(total);
      rew.push_back(e.accumulated_reward);
      len.push_back(e.length);
      failed.push_back(e.failed ? 1.0 : 0.0);
    }
    o::Series tr{"episodes", steps, rew, 160, 160, 160};
    tr.points = true;
    o::write_plot(
        (dir / "plots" / "training.png").string(),
        {o::Panel{what + "training: accumulated reward", "environment steps", "accumulated reward",
                  {tr, o::Series{"mean of 50", steps, o::moving_average(rew, 50)}}},
         o::Panel{what + "training: episode length", "environment steps", "steps",
                  {o::Series{"mean of 50", steps, o::moving_average(len, 50)}}},
         o::Panel{what + "training: failure rate", "environment steps", "failed share",
                  {o::Series{"mean of 50", steps, o::moving_average(failed, 50), 214, 39, 40}}}});
  }

  // plots/clip_episode_N.png and .avi: the first logged episode played again in one process
  // with its actions: camera frames every 5 steps beside the top-down map, and a clip of
  // every step.
  static void write_clip(const fs::path& dir) {
    if (!fs::exists(dir / "actions.jsonl") || !fs::exists(dir / "config.json")) return;
    const auto log = follow::node::read_episode_log((dir / "actions.jsonl").string());
    if (log.empty()) return;
    const std::string config = read_text(dir / "config.json");
    const auto& [episode, record] = *log.begin();
    const fs::path frames = dir / "plots" / ("clip_episode_" + std::to_string(episode));
    const fs::path strip = dir / "plots" / ("clip_episode_" + std::to_string(episode) + ".png");
    const fs::path video = dir / "plots" / ("clip_episode_" + std::to_string(episode) + ".avi");
    follow::proc::SpawnOptions o;
    o.log_file = (dir / "logs" / "sim_frames.log").string();
    follow::proc::Child clip({find_executable("sim_bridge", "sim_frames"), json_string(config, "scenario_file", dir / "config.json"),
                              "--out", frames.string(), "--actions", (dir / "actions.jsonl").string(), "--episode",
                              std::to_string(episode), "--every", "5", "--strip", strip.string(), "--video", video.string()},
                             o);
    const auto st = clip.wait_for(120s);
    if (!st || !st->ok()) throw std::runtime_error("the episode clip failed; see " + o.log_file);
    fs::remove_all(frames);  // the strip holds them
  }

 private:
  std::vector<const follow::scenario::Scenario*> scenarios_;
  const follow::scenario::Scenario& scenario_;  // the first: reward, termination, control period
  std::string name_;
  Settings settings_;
  fs::path dir_;
  std::string policy_;
  int retried_ = 0;
  follow::orchestrator::RunSummary summary_;
  long steps_ = 0;
  Clock::time_point t0_;
  std::vector<follow::reward::EpisodeMetrics> done_;
  std::vector<std::unique_ptr<Proc>> procs_;
  std::ofstream log_;
  // Destroyed in reverse: the waiter lets go of the readers' conditions, then the readers
  // and writers go, then their participant.
  std::unique_ptr<dds::Participant> participant_;
  std::vector<Env> envs_;
  dds::Waiter waiter_;
};

// Why scenario `b` cannot train in one mix with `a` ("" when it can): the environments of a
// run share one judge's settings, one learner's control period.
std::string mix_mismatch(const follow::scenario::Scenario& a, const follow::scenario::Scenario& b) {
  const auto &ra = a.reward, &rb = b.reward;
  const auto &ta = a.termination, &tb = b.termination;
  if (a.control_period != b.control_period)
    return b.name + "'s control period differs (" + std::to_string(b.control_period) + " s, not " +
           std::to_string(a.control_period) + " s)";
  if (ra.A != rb.A || ra.B != rb.B || ra.C != rb.C || ra.d != rb.d || ra.alpha != rb.alpha)
    return b.name + "'s reward differs";
  if (ta.lost_distance != tb.lost_distance || ta.lost_steps != tb.lost_steps || ta.max_steps != tb.max_steps ||
      ta.collisions != tb.collisions)
    return b.name + "'s termination differs";
  return "";
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) die(file.string() + ": cannot read");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// "key":"value" and "key":number in the flat JSON this program writes.
std::string json_string(const std::string& s, const std::string& key, const fs::path& file) {
  const std::string k = "\"" + key + "\":\"";
  const auto at = s.find(k);
  if (at == std::string::npos) die(file.string() + ": no \"" + key + "\" (not a run directory?)");
  return s.substr(at + k.size(), s.find('"', at + k.size()) - at - k.size());
}
std::string json_number(const std::string& s, const std::string& key, const fs::path& file) {
  const std::string k = "\"" + key + "\":";
  const auto at = s.find(k);
  if (at == std::string::npos) die(file.string() + ": no \"" + key + "\" (not a run directory?)");
  return s.substr(at + k.size(), s.find_first_of(",}", at + k.size()) - at - k.size());
}

// Every episode of the original log against its replay: same steps, same hash.
int compare_replay(const fs::path& original, const fs::path& replayed) {
  const auto a = follow::node::read_episode_log(original.string());
  const auto b = follow::node::read_episode_log(replayed.string());
  int same = 0;
  std::string differ;
  for (const auto& [episode, r] : a) {
    const auto it = b.find(episode);
    if (it != b.end() && it->second.observation_hash == r.observation_hash && it->second.steps == r.steps &&
        it->second.actions == r.actions)
      ++same;
    else
      differ += (differ.empty() ? "" : ", ") + std::to_string(episode);
  }
  std::fprintf(stderr, "replay: %d of %zu episodes reproduced their observations and rewards bit for bit%s%s\n",
               same, a.size(), differ.empty() ? "" : "; differ: ", differ.c_str());
  return differ.empty() ? 0 : 3;
}

// Runs a benchmark tool, its standard output captured; exits on failure naming it.
std::string run_tool(const std::vector<std::string>& argv, std::chrono::seconds limit) {
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  follow::proc::Child c(argv, o);
  const std::string out = c.read_output(limit);
  const auto st = c.wait_for(limit);
  if (!st || !st->ok()) die(argv[0] + " failed (" + (st ? st->describe() : "timed out") + ")");
  return out;
}

double number_after(const std::string& s, const std::string& key, std::size_t from = 0) {
  const auto at = s.find("\"" + key + "\":", from);
  if (at == std::string::npos) return NAN;
  return std::strtod(s.c_str() + at + key.size() + 3, nullptr);
}

// An orchestrator run of `args` into `dir` (emptied first): its environment steps per second.
double run_steps_per_second(const fs::path& dir, std::vector<std::string> args) {
  fs::remove_all(dir);
  args.insert(args.begin(), find_executable("orchestrator", "orchestrator"));
  args.insert(args.end(), {"--out", dir.string()});
  run_tool(args, std::chrono::seconds(600));
  return number_after(read_text(dir / "throughput.json"), "steps_per_second");
}

// orchestrator bench: the figures of every layer on this machine, in one table.
int run_bench(int episodes, const std::string& env_list, long train_steps, const fs::path& out) {
  fs::create_directories(out);
  std::vector<int> counts;
  std::stringstream list(env_list);
  for (std::string item; std::getline(list, item, ',');) {
    try {
      counts.push_back(std::stoi(item));
    } catch (const std::exception&) {
      die("--envs " + env_list + ": not a list of counts like 1,2,4");
    }
    if (counts.back() < 1 || counts.back() > 64) die("--envs " + env_list + ": counts go from 1 to 64");
  }
  std::fprintf(stderr, "bench: DDS transport...\n");
  const std::string dds = run_tool({find_executable("follow_dds", "follow_dds_bench"), "--messages", "2000"}, 300s);
  std::fprintf(stderr, "bench: simulator...\n");
  const std::string sim = run_tool({find_executable("sim_bridge", "sim_bench"), "--frames", "500", "--steps", "200"}, 300s);
  std::fprintf(stderr, "bench: learner...\n");
  const std::string learner = run_tool({find_executable("a2c_agent", "a2c_bench"), "--envs", "8", "--json"}, 300s);
  auto json_of = [](const std::string& text) {  // the tool's last line, its JSON
    const std::string j = text.substr(text.rfind("{\"benchmark\""));
    return j.substr(0, j.rfind('}') + 1);
  };
  const std::string sim_json = json_of(sim), dds_json = json_of(dds);
  std::vector<std::pair<int, double>> graph;
  for (int n : counts) {
    std::fprintf(stderr, "bench: %d environment(s) through DDS, oracle, %d episodes...\n", n, episodes);
    graph.emplace_back(n, run_steps_per_second(out / ("envs" + std::to_string(n)),
                                               {"eval", "test_base_square", "--policy", "oracle", "--episodes",
                                                std::to_string(episodes), "--envs", std::to_string(n)}));
  }
  // The learned policy through the graph, and training: the learner and 8 environments
  // sharing the machine's cores.
  std::fprintf(stderr, "bench: the shipped policy through DDS, 4 env(s), %d episodes...\n", episodes);
  const double policy_rate = run_steps_per_second(
      out / "policy",
      {"eval", "test_base_square", "--policy", shipped_policy(), "--episodes", std::to_string(episodes), "--envs", "4"});
  std::fprintf(stderr, "bench: training through DDS, 8 env(s), %ld steps...\n", train_steps);
  const double train_rate = run_steps_per_second(
      out / "train", {"train", "--steps", std::to_string(train_steps), "--episodes", "1000000", "--envs", "8"});
  struct rusage children {};
  getrusage(RUSAGE_CHILDREN, &children);
  const double in_process = 1000.0 / number_after(sim_json, "median", sim_json.find("env_step_ms"));
  const auto image = dds_json.find("sensor_msgs");
  std::printf("| figure | value |\n|---|---|\n");
  std::printf("| render 128x128 rgb8 (OSMesa, one thread), median | %.3f ms |\n",
              number_after(sim_json, "median", sim_json.find("render_ms")));
  std::printf("| physics, one 0.5 s control step, median | %.3f ms |\n",
              number_after(sim_json, "median", sim_json.find("physics_step_ms")));
  std::printf("| DDS one-way latency, 128x128 Image, median / p99 | %.0f / %.0f us |\n",
              number_after(dds_json, "one_way_median_us", image), number_after(dds_json, "one_way_p99_us", image));
  std::printf("| DDS one-way latency, 16-byte message, median / p99 | %.0f / %.0f us |\n",
              number_after(dds_json, "one_way_median_us", dds_json.find("\"bytes\":16")),
              number_after(dds_json, "one_way_p99_us", dds_json.find("\"bytes\":16")));
  std::printf("| environment steps/s in one process, no DDS (physics + render) | %.0f |\n", in_process);
  for (const auto& [n, rate] : graph)
    std::printf("| environment steps/s through the DDS graph, oracle, %d env(s) | %.0f (%.1fx below one process, %.0fx the paper's 4.6) |\n",
                n, rate, in_process / rate, rate / 4.6);
  std::printf("| environment steps/s through the DDS graph, the shipped policy, 4 env(s) | %.0f |\n", policy_rate);
  std::printf("| training steps/s through the DDS graph, A2C, 8 env(s) | %.0f (%.0f min for the shipped policy's 250k steps) |\n",
              train_rate, 250000.0 / train_rate / 60.0);
  std::printf("| policy inference, batch 1 / batch 8, with LSTM state | %.2f / %.2f ms |\n",
              number_after(learner, "inference_batch1_ms"), number_after(learner, "inference_batch8_ms"));
  std::printf("| A2C update, T=20 x N=8 | %.0f ms (%.2f ms a sample) |\n", number_after(learner, "update_ms"),
              number_after(learner, "update_ms_per_sample"));
  std::printf("| learner alone (inference + update) | %.0f environment steps/s |\n",
              number_after(learner, "learner_steps_per_s"));
  std::printf("| peak RSS of the largest process | %.0f MiB |\n", children.ru_maxrss / 1024.0);
  std::ostringstream js;
  js << "{\"sim\":" << sim_json << ",\"dds\":" << dds_json << ",\"learner\":" << learner.substr(0, learner.find('\n'))
     << ",\"in_process_steps_per_s\":" << in_process << ",\"graph\":[";
  for (std::size_t i = 0; i < graph.size(); ++i)
    js << (i ? "," : "") << "{\"envs\":" << graph[i].first << ",\"steps_per_s\":" << graph[i].second << "}";
  js << "],\"policy_graph_steps_per_s\":" << policy_rate << ",\"training_steps_per_s\":" << train_rate
     << ",\"paper_steps_per_s\":4.6,\"peak_rss_mib\":" << children.ru_maxrss / 1024.0 << "}";
  std::ofstream(out / "bench.json") << js.str() << "\n";
  std::printf("\n%s\n", js.str().c_str());
  return 0;
}

// The policy `eval` runs when none is named: the one shipped with a2c_agent.
std::string shipped_policy() {
  const fs::path p = fs::path(follow::proc::executable_dir()) / ".." / ".." / "a2c_agent" / "share" / "a2c_agent" /
                     "policy" / kShippedPolicy;
  if (!fs::is_regular_file(p))
    die("the shipped policy " + p.string() + " is not installed (build a2c_agent), or name one with --policy");
  return fs::weakly_canonical(p).string();
}

// The suite's report: the paper's table over its tests (one summary a test), beside the
// paper's failure rates, and plots/suite.png.
void write_suite_report(const fs::path& dir, const std::vector<follow::orchestrator::RunSummary>& rows) {
  namespace o = follow::orchestrator;
  const std::string policy = rows.empty() ? std::string() : rows.front().policy;
  const std::string report = o::suite_markdown(rows, "Run directory: " + dir.string() + "; one folder a test.");
  std::ofstream(dir / "report.md") << report;
  std::ofstream js(dir / "summary.json");
  js << "[";
  for (std::size_t i = 0; i < rows.size(); ++i) js << (i ? ",\n" : "") << o::to_json(rows[i]);
  js << "]\n";
  std::printf("\n%s", report.c_str());
  try {
    std::vector<double> x, ours, paper;
    std::vector<o::Series> series;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      x.push_back(static_cast<double>(i + 1));
      ours.push_back(rows[i].failure_rate);
      series.push_back(o::Series{i == 0 ? "95% interval" : "", {i + 1.0, i + 1.0},
                                 {rows[i].failure_rate_95.low, rows[i].failure_rate_95.high}, 150, 150, 150});
      if (const auto pr = o::paper_failure_rate(rows[i].scenario)) paper.push_back(*pr);
    }
    o::Series ours_s{"this policy", x, ours, 31, 119, 180};
    ours_s.points = true;
    series.push_back(ours_s);
    if (paper.size() == x.size()) {
      o::Series paper_s{"the paper", x, paper, 214, 39, 40};
      paper_s.points = true;
      series.push_back(paper_s);
    }
    fs::create_directories(dir / "plots");
    std::string tests;
    for (std::size_t i = 0; i < rows.size(); ++i) {  // test_rotated_rectangle: "2 rotated"
      std::string name = rows[i].scenario;
      if (name.rfind("test_", 0) == 0) name = name.substr(5);
      tests += (i ? ", " : "") + std::to_string(i + 1) + " " + name.substr(0, name.find('_'));
    }
    o::write_plot((dir / "plots" / "suite.png").string(),
                  {o::Panel{policy + ": failure rate per test", "test (" + tests + ")", "failure rate", series}});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());  // the report stands without it
  }
}

// The generalization suite's scenarios, written under `dir` and appended to `suite`: the
// first `worlds` of the family's test split (worlds/), then the paper's five tests with
// fresh seeds, then the same with the robot's speed scaled by 0.8-1.2 and an action
// lasting 0.4-0.6 s, drawn per episode (variants/). Returns their labels in run order.
std::vector<follow::orchestrator::LabelledRun> generalization_scenarios(const std::string& family_name, int worlds,
                                                                        const fs::path& dir,
                                                                        std::vector<follow::scenario::Scenario>& suite) {
  namespace sc = follow::scenario;
  const sc::Family family = sc::load_family(sc::resolve_family(family_name));
  const sc::Split& test = sc::find_split(family, "test");
  std::fprintf(stderr, "orchestrator: generalization: writing %d held-out worlds of %s (test split %llu-%llu) to %s\n",
               worlds, family.name.c_str(), static_cast<unsigned long long>(test.first),
               static_cast<unsigned long long>(test.first + static_cast<std::uint64_t>(worlds) - 1),
               (dir / "worlds").c_str());
  std::vector<follow::orchestrator::LabelledRun> labels;
  for (const auto& f : follow::orchestrator::generate_split(family, "test", test.first, worlds, (dir / "worlds").string())) {
    suite.push_back(sc::load_scenario(f));
    labels.push_back({{}, "worlds", "", suite.back().tags});
  }
  fs::create_directories(dir / "variants");
  for (const char* group : {"fresh", "varied"}) {
    for (const char* test_name : kPaperTests) {
      const sc::Scenario original = sc::load_scenario(sc::resolve_scenario(test_name));
      sc::ScenarioVariant v;
      v.name = std::string(test_name) + "-" + group;
      // Fresh seeds: never the seeds in the tests' files, nor those of the other protocol.
      v.seed = original.seed + (std::string(group) == "fresh" ? 100000u : 200000u);
      v.note = "fresh seeds (" + std::to_string(*v.seed) + ")";
      if (std::string(group) == "varied") {
        v.robot_speed_scale = sc::Range{0.8, 1.2};
        v.control_period = sc::Range{0.4, 0.6};
        v.note += ", the base's speed x0.8-1.2 and an action lasting 0.4-0.6 s, drawn per episode";
      }
      const fs::path file = dir / "variants" / (v.name + ".yaml");
      std::ofstream(file) << sc::scenario_variant_yaml(original.file, v);
      suite.push_back(sc::load_scenario(file.string()));
      labels.push_back({{}, group, test_name, {}});
    }
  }
  return labels;
}

// plots/worst_worlds.png: the maps and first frames of the held-out worlds that failed most.
void write_worst_sheet(const fs::path& dir, const std::vector<follow::orchestrator::LabelledRun>& runs) {
  std::vector<std::string> files, captions;
  for (const auto* r : follow::orchestrator::worst_worlds(runs, 8)) {
    files.push_back((dir / "worlds" / (r->summary.scenario + ".yaml")).string());
    captions.push_back(r->summary.scenario + ": " + std::to_string(r->summary.failures) + "/" +
                       std::to_string(r->summary.episodes) + " failed");
  }
  if (files.empty()) return;
  fs::create_directories(dir / "plots");
  follow::orchestrator::write_scenario_sheet(files, captions, (dir / "plots" / "worst_worlds.png").string(), 4);
}

// A generalization suite's runs read back from its folder, with their scenarios' labels:
// the held-out worlds by name, then the fresh and varied tests in the paper's order.
std::vector<follow::orchestrator::LabelledRun> read_generalization(const fs::path& dir) {
  std::vector<follow::orchestrator::LabelledRun> worlds, tests;
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "config.json") && fs::exists(e.path() / "episodes.csv")) runs.push_back(e.path());
  std::sort(runs.begin(), runs.end());
  for (const auto& r : runs) {
    follow::orchestrator::LabelledRun l;
    l.summary = Run::read_summary(r);
    const std::string name = r.filename().string();
    for (const char* group : {"fresh", "varied"}) {
      const std::string suffix = std::string("-") + group;
      if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        l.group = group;
        l.base = name.substr(0, name.size() - suffix.size());
      }
    }
    if (l.group.empty()) {
      l.group = "worlds";
      l.tags = follow::scenario::load_scenario_tags(
          json_string(read_text(r / "config.json"), "scenario_file", r / "config.json"));
      worlds.push_back(l);
    } else {
      tests.push_back(l);
    }
  }
  auto rank = [](const follow::orchestrator::LabelledRun& l) {
    const auto it = std::find(std::begin(kPaperTests), std::end(kPaperTests), l.base);
    return std::pair(l.group, static_cast<int>(it - std::begin(kPaperTests)));
  };
  std::stable_sort(tests.begin(), tests.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  worlds.insert(worlds.end(), tests.begin(), tests.end());
  if (worlds.empty()) die(dir.string() + ": no runs of a generalization suite in it");
  return worlds;
}

// The generalization report (report.md, summary.json with a row a run) and a sheet of the
// worlds that failed most.
void write_generalization_report(const fs::path& dir, const std::vector<follow::orchestrator::LabelledRun>& runs) {
  namespace o = follow::orchestrator;
  const std::string report = o::generalization_markdown(
      {runs}, "Run directory: " + dir.string() + "; one folder a run, the held-out worlds in worlds/, the test "
              "variants in variants/. Compare policies with: orchestrator report DIR DIR ...");
  std::ofstream(dir / "report.md") << report;
  std::ofstream js(dir / "summary.json");
  js << "[";
  for (std::size_t i = 0; i < runs.size(); ++i) js << (i ? ",\n" : "") << o::to_json(runs[i].summary);
  js << "]\n";
  std::printf("\n%s", report.c_str());
  try {
    write_worst_sheet(dir, runs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());  // the report stands without it
  }
}

// A learned policy file is loaded once before anything is spawned: a file that is not a
// policy, or one of another network, fails here with the loader's one line.
void check_policy_file(const std::string& file) {
  follow::proc::SpawnOptions o;
  o.capture_stdout = true;
  follow::proc::Child check({find_executable("a2c_agent", "a2c_agent"), "--mode", "eval", "--check", "--policy", file}, o);
  check.read_output(60s);
  const auto st = check.wait_for(60s);
  if (!st || !st->ok()) std::exit(2);  // a2c_agent said what is wrong on stderr
}

// The episodes a checkpoint has seen, from the counters the agent writes beside it.
std::uint32_t resumed_episodes(const std::string& checkpoint) {
  const fs::path side = fs::path(checkpoint).replace_extension(".json");
  return static_cast<std::uint32_t>(std::stoul(json_number(read_text(side), "episodes", side)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"orchestrator: runs the person-following graph per scenario and reports"};
  app.require_subcommand(1);
  auto* scenarios = app.add_subcommand("scenarios", "list the scenarios");
  auto* eval = app.add_subcommand("eval", "evaluate a policy on a scenario");
  auto* train = app.add_subcommand("train", "train the A2C agent on a scenario");
  auto* demo = app.add_subcommand("demo", "one episode in real time, for watching with rviz2 and ros2 topic");
  std::vector<std::string> scenario_names;
  std::string policy, out, resume;
  bool sample = false;
  int episodes = 0;
  long steps = 0;
  std::optional<std::uint64_t> seed;
  double heartbeat_timeout = 10.0;
  double stall_timeout = 60.0;
  int envs = 0;
  double lr = 1e-4, entropy = 0.01, value_coef = 0.5, reward_scale = 0.1, max_grad_norm = 40.0;
  int rollout = 20, checkpoint_every = 50;
  double realtime = 0.0;
  for (CLI::App* sub : {eval, demo}) {
    sub->add_option("--policy", policy,
                    "oracle | safe-oracle | vision | random | a policy file written by train (default: the shipped policy, " +
                        std::string(kShippedPolicy) + ")");
    sub->add_flag("--sample", sample, "a learned policy draws its actions from its distribution (default: greedy)");
    sub->add_option("--realtime", realtime, "sim_bridge steps on its own at this real-time factor (demo: 1)")
        ->check(CLI::Range(0.0, 1000.0));
  }
  eval->add_option("scenarios", scenario_names,
                   "scenario names or files, 'paper' for the paper's five tests (default), or 'generalization' for "
                   "the held-out suite: procedural test worlds, then the five tests with fresh seeds, then with the "
                   "robot's speed and the action duration varied");
  int worlds = 50;
  eval->add_option("--worlds", worlds, "generalization: held-out worlds of the family's test split")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  std::string family_name = "rooms-v1";
  eval->add_option("--family", family_name, "generalization: the procedural family whose test split is held out")
      ->capture_default_str();
  train->add_option("scenarios", scenario_names,
                    "scenario name or file (default: train_base_square); several train on a mix, environment k "
                    "running the (k mod n)th, with the first one's reward and termination");
  demo->add_option("scenario", scenario_names, "scenario name or file (default: test_base_square)")->expected(0, 1);
  for (CLI::App* sub : {eval, train, demo}) {
    sub->add_option("--episodes", episodes, "episodes (default: the scenario's)")->check(CLI::Range(1, 1000000));
    sub->add_option("--seed", seed, "run seed (default: the scenario's)");
    sub->add_option("--out", out, "run directory (default: runs/SCENARIO-POLICY-seedS)");
    sub->add_option("--envs", envs, "environment instances side by side, under /env0 ... /envN-1 (default: eval 1, train 8)")
        ->check(CLI::Range(1, 64));
    sub->add_option("--heartbeat-timeout", heartbeat_timeout, "s of silence before a node is restarted")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 3600.0));
    sub->add_option("--stall-timeout", stall_timeout,
                    "s a running episode may go without a step (its nodes alive) before it runs again")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 3600.0));
  }
  train->add_option("--steps", steps, "stop after this many environment steps as well")->check(CLI::Range(1L, 1000000000L));
  train->add_option("--resume", resume, "a checkpoint (RUN/agent/latest.pt) to go on from")->check(CLI::ExistingFile);
  train->add_option("--lr", lr, "Adam learning rate")->capture_default_str()->check(CLI::PositiveNumber);
  train->add_option("--entropy", entropy, "entropy bonus")->capture_default_str()->check(CLI::Range(0.0, 10.0));
  train->add_option("--value-coef", value_coef, "weight of the critic's loss")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  train->add_option("--max-grad-norm", max_grad_norm, "gradient norm clip")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  train->add_option("--rollout", rollout, "steps per environment between updates")->capture_default_str()->check(CLI::Range(1, 10000));
  train->add_option("--reward-scale", reward_scale, "rewards are multiplied by this for learning")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  std::optional<double> reward_floor;
  double collision_penalty = 0.0;
  long critic_warmup = 0;
  double aux_coef = 0.0, teacher_coef = 0.0;
  train->add_option("--reward-floor", reward_floor,
                    "learning only: Eq. 1 rewards below this count as this (default: none, the paper's)");
  train->add_option("--collision-penalty", collision_penalty,
                    "learning only: subtracted on the last step of an episode a collision ended")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  train->add_option("--critic-warmup", critic_warmup,
                    "the first N updates train the critic head alone (for a fine-tune with --resume on a new task)")
      ->capture_default_str()
      ->check(CLI::Range(0L, 1000000L));
  train->add_option("--aux-coef", aux_coef,
                    "learning only: weight of an auxiliary loss predicting the person's relative pose from the "
                    "frames, labelled by the simulator (0: none, the paper's)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  train->add_option("--teacher-coef", teacher_coef,
                    "learning only: weight of a cross-entropy to the oracle follower's action on the simulator's "
                    "ground truth, at the steps the agent visits (0: none, the paper's)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  std::vector<long> teacher_decay;
  train->add_option("--teacher-decay", teacher_decay,
                    "learning only: START END, environment steps over which the teacher's weight falls linearly "
                    "to 0 (default: constant)")
      ->expected(2)
      ->check(CLI::Range(0L, 1000000000L));
  double pg_coef = 1.0;
  train->add_option("--pg-coef", pg_coef,
                    "weight of the policy-gradient term (1: the paper's; 0 with a teacher: the actor learns by "
                    "imitation alone)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  std::vector<double> teacher_drive;
  train->add_option("--teacher-drive", teacher_drive,
                    "learning only: P END, the probability that the teacher's action is taken in place of the "
                    "learner's, falling linearly from P to 0 at END environment steps (default: never)")
      ->expected(2);
  bool allow_lookalikes = false;
  train->add_flag("--allow-lookalikes", allow_lookalikes,
                  "train on scenarios shaped after the paper's tests (derived_from in their files); what such a "
                  "policy scores on those tests says little about worlds it has not seen");
  bool safe_teacher = false;
  train->add_flag("--safe-teacher", safe_teacher,
                  "learning only: the teacher keeps clear of the walls and obstacles of each environment's world "
                  "(the plain oracle knows nothing of them)");
  train->add_option("--checkpoint-every", checkpoint_every, "episodes between checkpoints")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  auto* replay = app.add_subcommand("replay", "play a run's logged actions again and check its observation hashes");
  std::string replay_dir;
  replay->add_option("run_dir", replay_dir, "the run directory to replay")->required()->check(CLI::ExistingDirectory);
  replay->add_option("--out", out, "run directory of the replay (default: RUN_DIR-replay)");
  replay->add_option("--envs", envs, "environment instances side by side")->check(CLI::Range(1, 64));
  auto* bench = app.add_subcommand("bench", "every performance figure of the workspace, as a table and JSON");
  std::string bench_envs = "1,2,4";
  bench->add_option("--episodes", episodes, "oracle episodes of test_base_square per environment count (default 8)")
      ->check(CLI::Range(1, 100000));
  bench->add_option("--envs", bench_envs, "environment counts to step through DDS")->capture_default_str();
  bench->add_option("--out", out, "folder for the runs and bench.json (default: runs/bench)");
  long bench_train_steps = 4000;
  bench->add_option("--train-steps", bench_train_steps, "environment steps of the training it times")
      ->capture_default_str()
      ->check(CLI::Range(100L, 10000000L));
  auto* report = app.add_subcommand("report", "rebuild summary.json and report.md of a run directory");
  std::vector<std::string> report_dirs;
  report->add_option("run_dir", report_dirs,
                     "run directory, a suite's folder of them, or several generalization suites' folders to compare "
                     "side by side")
      ->required()
      ->check(CLI::ExistingDirectory);
  std::string compare_out;
  report->add_option("--out", compare_out, "with several generalization suites: the Markdown file to write (default: print)");
  CLI11_PARSE(app, argc, argv);

  try {
    if (*scenarios) {
      for (const auto& dir : follow::scenario::scenario_search_path())
        for (const auto& f : follow::scenario::list_scenario_files(dir)) {
          const auto s = follow::scenario::load_scenario(f);
          const std::string note = s.derived_from.empty() ? "" : "  LOOK-ALIKE of " + s.derived_from_text();
          std::printf("%-24s %5d episodes  %s%s\n", s.name.c_str(), s.episodes, f.c_str(), note.c_str());
        }
      return 0;
    }
    if (*report) {
      const std::string run_dir = report_dirs.front();
      const bool gen = fs::is_directory(fs::path(run_dir) / "variants") || fs::is_directory(fs::path(run_dir) / "worlds");
      if (report_dirs.size() > 1 || gen) {
        std::vector<std::vector<follow::orchestrator::LabelledRun>> suites;
        for (const auto& d : report_dirs) {
          if (!fs::is_directory(fs::path(d) / "variants") && !fs::is_directory(fs::path(d) / "worlds"))
            die(d + ": not a generalization suite's folder (no worlds/ or variants/); only those compare side by side");
          suites.push_back(read_generalization(d));
          if (suites.back().size() != suites.front().size())
            die(d + ": holds " + std::to_string(suites.back().size()) + " runs, " + report_dirs.front() + " " +
                std::to_string(suites.front().size()) + ": compare suites of the same episodes");
        }
        if (suites.size() == 1) {
          write_generalization_report(run_dir, suites.front());
          return 0;
        }
        std::string dirs;
        for (const auto& d : report_dirs) dirs += (dirs.empty() ? "" : ", ") + d;
        const std::string md = follow::orchestrator::generalization_markdown(suites, "Suites: " + dirs + ".");
        if (compare_out.empty()) std::printf("%s", md.c_str());
        else std::ofstream(compare_out) << md;
        return 0;
      }
      if (!fs::exists(fs::path(run_dir) / "config.json")) {  // a suite: one run directory a test
        std::vector<fs::path> runs;
        for (const auto& e : fs::directory_iterator(run_dir))
          if (fs::exists(e.path() / "config.json") && fs::exists(e.path() / "episodes.csv")) runs.push_back(e.path());
        if (runs.empty()) die(run_dir + ": neither a run directory (config.json) nor a folder of them");
        auto rank = [](const fs::path& d) {
          const auto it = std::find(std::begin(kPaperTests), std::end(kPaperTests), d.filename().string());
          return std::pair(static_cast<int>(it - std::begin(kPaperTests)), d.filename().string());
        };
        std::sort(runs.begin(), runs.end(), [&](const fs::path& x, const fs::path& y) { return rank(x) < rank(y); });
        std::vector<follow::orchestrator::RunSummary> rows;
        for (const auto& r : runs) rows.push_back(Run::summarise_dir(r));
        write_suite_report(run_dir, rows);
        return 0;
      }
      Run::summarise_dir(run_dir);
      return 0;
    }
    if (*bench) return run_bench(episodes > 0 ? episodes : 8, bench_envs, bench_train_steps, out.empty() ? "runs/bench" : out);
    if (*replay) {
      const fs::path from(replay_dir);
      const std::string config = read_text(from / "config.json");
      if (json_string(config, "scenario", from / "config.json").find('+') != std::string::npos)
        die((from / "config.json").string() + ": a run of several scenarios; replay plays one scenario's runs only");
      const auto logged = follow::node::read_episode_log((from / "actions.jsonl").string());
      if (logged.empty()) die((from / "actions.jsonl").string() + ": no finished episode to replay");
      scenario_names = {json_string(config, "scenario_file", from / "config.json")};
      seed = std::stoull(json_number(config, "seed", from / "config.json"));
      episodes = static_cast<int>(logged.rbegin()->first) + 1;
      if (out.empty()) out = from.string() + "-replay";
    }
    // Everything is checked before anything is spawned.
    const bool training = train->parsed();
    if (demo->parsed()) {
      if (realtime == 0.0) realtime = 1.0;
      if (episodes == 0) episodes = 1;
    }
    if (scenario_names.empty()) scenario_names = {training ? "train_base_square" : eval->parsed() ? "paper" : "test_base_square"};
    std::vector<std::string> names;
    bool generalization = false;
    for (const auto& n : scenario_names) {
      if (n == "paper") {
        names.insert(names.end(), std::begin(kPaperTests), std::end(kPaperTests));
      } else if (n == "generalization" && eval->parsed()) {
        generalization = true;  // its scenarios are written once the run directory is known
      } else {
        names.push_back(n);
      }
    }
    if (generalization && !names.empty()) die("eval generalization is a suite of its own: name no other scenario with it");
    std::vector<follow::scenario::Scenario> suite;
    for (const auto& n : names) suite.push_back(follow::scenario::load_scenario(follow::scenario::resolve_scenario(n)));
    // Training on several scenarios is one run of their mix; an evaluation of several, a suite.
    std::vector<const follow::scenario::Scenario*> mix;
    if (training)
      for (const auto& sc : suite) {
        if (sc.tag("split") == "test")
          die("train " + sc.name + ": a scenario of the test split of family " + sc.tag("family") +
              ", held out for the final evaluation; train on its train split (follow_scenarios generate " +
              sc.tag("family") + " --split train ...)");
        if (!sc.derived_from.empty() && !allow_lookalikes)
          die("train " + sc.name + ": a look-alike of " + sc.derived_from_text() + " (derived_from in " + sc.file +
              "); pass --allow-lookalikes to train on it all the same");
        if (const std::string why = mix_mismatch(suite.front(), sc); !why.empty())
          die("train " + suite.front().name + " " + sc.name + ": a mix shares one reward, termination and control period, and " + why);
        mix.push_back(&sc);
      }
    Settings settings;
    settings.train = training;
    settings.step_budget = steps;
    if (training) {
      policy = "a2c";
      auto exact = [](double v) {  // std::to_string would print 1e-7 as 0.000000
        char b[32];
        std::snprintf(b, sizeof b, "%.15g", v);
        return std::string(b);
      };
      settings.agent_args = {"--lr", exact(lr), "--entropy", exact(entropy), "--value-coef", exact(value_coef),
                             "--rollout", std::to_string(rollout), "--reward-scale", exact(reward_scale),
                             "--max-grad-norm", exact(max_grad_norm),
                             "--checkpoint-every", std::to_string(checkpoint_every),
                             "--collision-penalty", exact(collision_penalty),
                             "--critic-warmup", std::to_string(critic_warmup),
                             "--aux-coef", exact(aux_coef), "--teacher-coef", exact(teacher_coef)};
      if (reward_floor) settings.agent_args.insert(settings.agent_args.end(), {"--reward-floor", exact(*reward_floor)});
      if (!teacher_decay.empty()) {
        if (teacher_decay[1] <= teacher_decay[0])
          die("--teacher-decay " + std::to_string(teacher_decay[0]) + " " + std::to_string(teacher_decay[1]) +
              ": END must be past START");
        if (teacher_coef <= 0.0) die("--teacher-decay needs a teacher (--teacher-coef > 0)");
        settings.agent_args.insert(settings.agent_args.end(), {"--teacher-decay", std::to_string(teacher_decay[0]),
                                                               std::to_string(teacher_decay[1])});
      }
      if (pg_coef != 1.0) {
        if (pg_coef == 0.0 && teacher_coef <= 0.0) die("--pg-coef 0 needs a teacher (--teacher-coef > 0)");
        settings.agent_args.insert(settings.agent_args.end(), {"--pg-coef", exact(pg_coef)});
      }
      if (!teacher_drive.empty()) {
        if (!(teacher_drive[0] >= 0.0 && teacher_drive[0] <= 1.0) || !(teacher_drive[1] >= 1.0 && teacher_drive[1] <= 1e12))
          die("--teacher-drive " + exact(teacher_drive[0]) + " " + exact(teacher_drive[1]) +
              ": P must be in [0, 1] and END at least 1 step");
        if (teacher_coef <= 0.0) die("--teacher-drive needs a teacher (--teacher-coef > 0)");
        settings.agent_args.insert(settings.agent_args.end(),
                                   {"--teacher-drive", exact(teacher_drive[0]), exact(teacher_drive[1])});
      }
      if (!resume.empty()) {
        settings.agent_args.insert(settings.agent_args.end(), {"--resume", resume});
        settings.first_episode = resumed_episodes(resume);
      }
    } else if (*replay) {
      policy = "replay";
      settings.replay_actions = fs::absolute(fs::path(replay_dir) / "actions.jsonl").string();
    } else if (policy != "oracle" && policy != "safe-oracle" && policy != "vision" && policy != "random") {
      if (policy.empty()) policy = shipped_policy();
      if (!fs::is_regular_file(policy))
        die("--policy " + policy + ": no such policy file (oracle, safe-oracle, vision, random, or a file written by train)");
      settings.policy_file = fs::absolute(policy).string();
      check_policy_file(settings.policy_file);
      if (sample) settings.agent_args.push_back("--sample");
      policy = "a2c:" + fs::path(policy).filename().string() + (sample ? " (sampled)" : "");
    }
    const std::string label = training ? "a2c-train" : (settings.policy_file.empty() ? policy : sample ? "a2c-sampled" : "a2c");
    if (envs == 0) envs = training ? 8 : 1;
    if (mix.size() > static_cast<std::size_t>(envs))
      die("train: " + std::to_string(mix.size()) + " scenarios need at least as many environments (--envs " +
          std::to_string(envs) + ")");
    if (safe_teacher) {
      if (teacher_coef <= 0.0) die("--safe-teacher needs a teacher (--teacher-coef > 0)");
      settings.agent_args.insert(settings.agent_args.end(), {"--teacher-world", world_files(mix, envs)});
    }
    // One run directory a scenario; a suite's runs lie in one folder with its own report.
    const fs::path suite_dir =
        out.empty() ? fs::path("runs") / ((generalization ? "generalization-" : "suite-") + label) : fs::path(out);
    std::vector<follow::orchestrator::LabelledRun> labels;  // the generalization suite's, a run each
    if (generalization) {
      if (fs::exists(suite_dir / "summary.json")) die((suite_dir / "summary.json").string() + " exists: choose a new --out");
      labels = generalization_scenarios(family_name, worlds, suite_dir, suite);
    }
    const bool several = !training && suite.size() > 1;
    auto dir_of = [&](const std::string& name, std::uint64_t scenario_seed) {
      if (several) return suite_dir / name;
      return out.empty() ? fs::path("runs") / (name + "-" + label + "-seed" + std::to_string(seed.value_or(scenario_seed)))
                         : fs::path(out);
    };
    // The runs to make: a scenario each, or a training run of them all.
    std::vector<std::vector<const follow::scenario::Scenario*>> runs;
    if (training) {
      runs.push_back(mix);
    } else {
      for (const auto& sc : suite) runs.push_back({&sc});
    }
    for (const auto& r : runs)
      if (const fs::path csv = dir_of(Run::mix_name(r), r.front()->seed) / "episodes.csv"; fs::exists(csv))
        die(csv.string() + " exists: choose a new --out (a run directory holds one run)");
    const int domain = claim_domain();
    follow::node::install_shutdown_handlers();
    settings.policy = policy;
    settings.realtime = realtime;
    settings.envs = envs;
    settings.domain = domain;
    settings.heartbeat_timeout = heartbeat_timeout;
    settings.stall_timeout = stall_timeout;
    std::vector<follow::orchestrator::RunSummary> done;
    int rc = 0;
    for (const auto& members : runs) {  // what differs between a suite's runs
      const auto& scenario = *members.front();
      const std::string name = Run::mix_name(members);
      Settings run_settings = settings;
      run_settings.episodes = episodes > 0 ? episodes : scenario.episodes;
      run_settings.seed = seed.value_or(scenario.seed);
      run_settings.dir = dir_of(name, scenario.seed);
      std::fprintf(stderr, "orchestrator: %s, policy %s, %d episodes, %d env(s), seed %llu, DDS domain %d, run directory %s\n",
                   name.c_str(), policy.c_str(), run_settings.episodes, envs,
                   static_cast<unsigned long long>(run_settings.seed), domain, run_settings.dir.c_str());
      Run run(members, run_settings);
      rc = run.execute();
      done.push_back(run.summary());
      if (rc != 0) break;
    }
    if (generalization) {
      for (std::size_t i = 0; i < done.size(); ++i) labels[i].summary = done[i];
      labels.resize(done.size());
      write_generalization_report(suite_dir, labels);
    } else if (several) {
      write_suite_report(suite_dir, done);
    }
    if (rc != 0 || !*replay) return rc;
    return compare_replay(fs::path(replay_dir) / "actions.jsonl", dir_of(suite.front().name, suite.front().seed) / "actions.jsonl");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orchestrator: %s\n", e.what());
    return 2;
  }
}
