// Training over DDS with the A2C agent as the policy process, end to end: checkpoints,
// resumption, the teacher and auxiliary labels, mixes of scenarios, a killed learner.
#include "orchestrator_fixture.hpp"

#include <fstream>
#include <map>

#include "a2c_agent/config.hpp"
#include "reward_monitor/episode_csv.hpp"

namespace {

using namespace follow::testing;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Training over DDS with the A2C agent as the policy process: short runs, counted in
// episodes, that check the files and the supervision, not what is learnt.
class Training : public Orchestrator {};

// With --overlap-update the update runs beside the next rollout: the run trains, updates,
// checkpoints (only while the learner is idle) and keeps the choice in its options file.
TEST_F(Training, TheUpdateBesideTheActingTrainsAndCheckpoints) {
  const auto run = dir_ / "train";
  auto t = start({"train", "--recipe", "paper", "--overlap-update", "--episodes", "10", "--envs", "2", "--rollout", "5",
                  "--checkpoint-every", "4", "--out", run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  EXPECT_NE(slurp(run / "logs" / "policy.log").find("updates beside the acting"), std::string::npos);
  EXPECT_FALSE(follow::a2c::read_training_options((run / "agent_config.json").string()).synchronous);
  for (const char* f : {"latest.pt", "latest.json", "policy.pt", "train_log.csv"})
    EXPECT_TRUE(fs::exists(run / "agent" / f)) << f;
  EXPECT_GE(counter(run / "agent" / "latest.json", "updates"), 2u);
  const std::string log = slurp(run / "agent" / "train_log.csv");
  EXPECT_EQ(log.find("nan"), std::string::npos) << log;
  EXPECT_GE(follow::reward::read_episode_csv((run / "episodes.csv").string()).episodes.size(), 10u);
  // The default is the paper's synchronous A2C.
  EXPECT_TRUE(follow::a2c::TrainingOptions{}.synchronous);
}

TEST_F(Training, ARunLeavesCheckpointsAPolicyThatEvalLoadsAndResumes) {
  const auto run = dir_ / "train", again = dir_ / "resumed", eval = dir_ / "eval";
  auto t = start({"train", "--recipe", "paper", "--episodes", "12", "--envs", "2", "--rollout", "5", "--checkpoint-every", "4",
                  "--out", run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  for (const char* f : {"latest.pt", "latest.json", "policy.pt", "train_log.csv"})
    EXPECT_TRUE(fs::exists(run / "agent" / f)) << f;
  EXPECT_TRUE(fs::exists(run / "plots" / "training.png"));
  EXPECT_GE(counter(run / "agent" / "latest.json", "episodes"), 8u);
  EXPECT_GE(counter(run / "agent" / "latest.json", "updates"), 1u);
  const std::string log = slurp(run / "agent" / "train_log.csv");
  EXPECT_EQ(log.rfind("update,env_steps,episodes,policy_loss", 0), 0u) << log;
  EXPECT_EQ(log.find("nan"), std::string::npos) << log;
  EXPECT_GE(follow::reward::read_episode_csv((run / "episodes.csv").string()).episodes.size(), 12u);

  // The policy file evaluates like any other policy.
  auto e = start({"eval", "test_base_square", "--policy", (run / "agent" / "policy.pt").string(), "--episodes", "2",
                  "--out", eval.string()});
  const auto se = e.wait_for(120s);
  ASSERT_TRUE(se && se->ok()) << (se ? se->describe() : "did not finish");
  EXPECT_EQ(follow::reward::read_episode_csv((eval / "episodes.csv").string()).episodes.size(), 2u);
  // Reports name the method that trained it, read from its run's agent_config.json.
  EXPECT_NE(slurp(eval / "config.json").find("\"policy\":\"A2C:policy.pt\""), std::string::npos)
      << slurp(eval / "config.json");

  // Resuming goes on counting: episodes, steps and updates continue from the checkpoint.
  // With a teacher's term this time: imitation beside A2C, after plain A2C.
  const auto before = counter(run / "agent" / "latest.json", "env_steps");
  auto r = start({"train", "--episodes", "4", "--envs", "2", "--rollout", "5", "--teacher-coef", "1", "--resume",
                  (run / "agent" / "latest.pt").string(), "--out", again.string()});
  const auto sr = r.wait_for(240s);
  ASSERT_TRUE(sr && sr->ok()) << (sr ? sr->describe() : "did not finish");
  EXPECT_NE(slurp(again / "logs" / "policy.log").find("a2c_agent: resumed"), std::string::npos);
  EXPECT_GT(counter(again / "agent" / "latest.json", "env_steps"), before);
  const auto resumed = follow::reward::read_episode_csv((again / "episodes.csv").string());
  ASSERT_FALSE(resumed.episodes.empty());
  for (const auto& ep : resumed.episodes)
    EXPECT_GE(ep.id.episode, counter(run / "agent" / "latest.json", "episodes")) << "episode numbers start again";
  auto e2 = start({"eval", "test_base_square", "--policy", (again / "agent" / "policy.pt").string(), "--episodes", "1",
                   "--out", (dir_ / "eval2").string()});
  const auto se2 = e2.wait_for(120s);
  ASSERT_TRUE(se2 && se2->ok()) << (se2 ? se2->describe() : "did not finish");
  EXPECT_NE(slurp(dir_ / "eval2" / "config.json").find("\"policy\":\"A2C then imitation+A2C:policy.pt\""),
            std::string::npos)
      << slurp(dir_ / "eval2" / "config.json");
}

// --prev-action: a network whose LSTM also takes the action before each frame trains (the
// teacher driving some steps, so some actions fed are the teacher's), evaluates from its
// policy file, and its checkpoint refuses to resume into a network without the input.
TEST_F(Training, ANetworkThatTakesThePreviousActionTrainsEvaluatesAndKeepsItsInputs) {
  const auto run = dir_ / "train", again = dir_ / "resumed", eval = dir_ / "eval";
  auto t = start({"train", "--recipe", "paper", "--prev-action", "--episodes", "4", "--envs", "2", "--rollout", "5",
                  "--teacher-coef", "1", "--teacher-drive", "0.5", "1000000", "--checkpoint-every", "2", "--out",
                  run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  EXPECT_NE(slurp(run / "logs" / "policy.log").find("the previous action into the LSTM"), std::string::npos)
      << slurp(run / "logs" / "policy.log");
  EXPECT_TRUE(follow::a2c::read_training_options((run / "agent_config.json").string()).prev_action);
  EXPECT_GE(counter(run / "agent" / "latest.json", "updates"), 1u);
  EXPECT_EQ(slurp(run / "agent" / "train_log.csv").find("nan"), std::string::npos);
  auto e = start({"eval", "test_base_square", "--policy", (run / "agent" / "policy.pt").string(), "--episodes", "1",
                  "--out", eval.string()});
  const auto se = e.wait_for(120s);
  ASSERT_TRUE(se && se->ok()) << (se ? se->describe() : "did not finish") << slurp(eval / "logs" / "policy.log");
  EXPECT_NE(slurp(eval / "logs" / "policy.log").find("the previous action into the LSTM"), std::string::npos);
  EXPECT_EQ(follow::reward::read_episode_csv((eval / "episodes.csv").string()).episodes.size(), 1u);
  auto r = start({"train", "--episodes", "2", "--envs", "1", "--rollout", "5", "--resume",
                  (run / "agent" / "latest.pt").string(), "--out", again.string()});
  const auto sr = r.wait_for(120s);
  ASSERT_TRUE(sr) << "did not finish";
  EXPECT_FALSE(sr->ok());
  const std::string log = slurp(again / "logs" / "policy.log");
  EXPECT_NE(log.find("latest.pt: the checkpoint's network takes the previous action"), std::string::npos) << log;
}

// The auxiliary and teacher losses learn from the ground truth the learner reads beside
// the frames: with no labels paired with the frames their losses would be 0.
TEST_F(Training, TheTeacherAndAuxiliaryLossesGetTheirLabelsFromTheSimulator) {
  const auto run = dir_ / "train";
  auto t = start({"train", "--recipe", "paper", "--episodes", "6", "--envs", "2", "--rollout", "5", "--teacher-coef", "1", "--aux-coef",
                  "0.5", "--out", run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  std::istringstream log(slurp(run / "agent" / "train_log.csv"));
  std::string line;
  std::getline(log, line);
  ASSERT_EQ(line.substr(line.rfind(",aux_loss")),
            ",aux_loss,teacher_loss,teacher_agreement,near_share,near_agreement,unseen_share,unseen_agreement");
  int rows = 0;
  while (std::getline(log, line)) {
    // An agreement over no step (none near the person, or none out of sight) is left empty.
    std::vector<double> v;
    std::istringstream cells(line + ",");
    for (std::string c; std::getline(cells, c, ',');) v.push_back(c.empty() ? 0.5 : std::stod(c));
    ASSERT_EQ(v.size(), 17u) << line;
    EXPECT_GT(v[10], 0.0) << "aux_loss: " << line;
    EXPECT_GT(v[11], 0.0) << "teacher_loss: " << line;
    for (int k : {12, 13, 14, 15, 16}) {
      EXPECT_GE(v[k], 0.0) << k << ": " << line;
      EXPECT_LE(v[k], 1.0) << k << ": " << line;
    }
    ++rows;
  }
  EXPECT_GE(rows, 2);
}

// A folder whose training log has an older version's columns is not written into: the
// learner stops at start naming the file, which keeps every row it had.
TEST_F(Training, ALogOfAnOlderVersionsColumnsIsRefusedAndKept) {
  const auto run = dir_ / "train";
  fs::create_directories(run / "agent");
  const std::string old =
      "update,env_steps,episodes,policy_loss,value_loss,entropy,mean_return,grad_norm,steps_per_s,"
      "mean_episode_reward,aux_loss,teacher_loss,teacher_agreement\n1,20,0,0.1,0.2,1.09,0.5,3,100,0,0,0,0\n";
  std::ofstream(run / "agent" / "train_log.csv") << old;
  auto t = start({"train", "--recipe", "paper", "--episodes", "2", "--envs", "1", "--rollout", "5", "--out", run.string()});
  const auto st = t.wait_for(120s);
  ASSERT_TRUE(st) << "did not finish";
  const std::string log = slurp(run / "logs" / "policy.log");
  EXPECT_NE(log.find("train_log.csv: its columns are an older version's"), std::string::npos) << log;
  EXPECT_EQ(slurp(run / "agent" / "train_log.csv"), old);
}

// --teacher-drive 1: the teacher takes every step of training, so the learner's episodes
// are the oracle's, which follows the person to the end; an untrained learner's own draws
// lose the person within some 20 steps.
TEST_F(Training, TheTeacherCanDriveTheLearnersEpisodes) {
  const auto run = dir_ / "train";
  auto t = start({"train", "--recipe", "paper", "--episodes", "2", "--envs", "2", "--rollout", "10", "--teacher-coef", "1", "--pg-coef",
                  "0", "--teacher-drive", "1", "1000000", "--out", run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  const auto episodes = follow::reward::read_episode_csv((run / "episodes.csv").string()).episodes;
  ASSERT_GE(episodes.size(), 2u);
  for (const auto& e : episodes) {
    EXPECT_FALSE(e.failed) << "episode " << e.id.episode << " failed after " << e.length << " steps";
    EXPECT_EQ(e.length, 150) << "episode " << e.id.episode;
  }
  // The learner's options went to it as one file of the run directory.
  EXPECT_NE(slurp(run / "config.json").find("agent_config.json\""), std::string::npos);
  const auto options = follow::a2c::read_training_options((run / "agent_config.json").string());
  EXPECT_FLOAT_EQ(options.a2c.pg_coef, 0.0f);
  EXPECT_DOUBLE_EQ(options.a2c.teacher_drive, 1.0);
  EXPECT_EQ(options.a2c.teacher_drive_end, 1000000u);
  EXPECT_EQ(options.a2c.rollout, 10);
}

// With --teacher-lead the learner's teacher aims where the person is going: driving every
// step, it takes the action the in-process replay's teacher with the same lead takes.
TEST_F(Training, ATeacherThatLeadsDrivesAsTheReplaysTeacherWithTheSameLead) {
  const auto run = dir_ / "train";
  auto t = start({"train", "--recipe", "paper", "--episodes", "2", "--envs", "2", "--rollout", "10", "--teacher-coef", "1",
                  "--pg-coef", "0", "--teacher-drive", "1", "1000000", "--safe-teacher", "--teacher-lead", "0.5", "--out",
                  run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  EXPECT_DOUBLE_EQ(follow::a2c::read_training_options((run / "agent_config.json").string()).teacher_lead, 0.5);
  for (const char* lead : {"0.5", "0"}) {
    auto x = start({"exits", run.string(), "--teacher-lead", lead});
    const auto sx = x.wait_for(60s);
    ASSERT_TRUE(sx && sx->code == 0) << slurp(run / "exits.md");
    const auto [acted, agreed] = teacher_agreement(run / "exits.csv");
    ASSERT_GT(acted, 100);
    if (std::string(lead) == "0.5")
      EXPECT_GE(agreed, acted * 98 / 100) << "a tie may break either way, nothing more";
    else
      EXPECT_LT(agreed, acted * 95 / 100) << "without the lead the teacher decides otherwise at some states";
  }
}

// Several scenarios named together train one run on their mix: environment k runs the
// (k mod n)th, each episode's CSV line names its own, and the run is named after them all.
TEST_F(Training, ScenariosNamedTogetherShareOutTheEnvironments) {
  const auto run = dir_ / "train";
  // With the teacher that keeps clear: each environment's learner gets its own world. The
  // teacher drives, so that every episode goes on about as long in either world and each
  // environment finishes some (an untrained learner's own episodes end after 10 to 100
  // steps, and the first 6 to end could all be one environment's).
  auto t = start({"train", "train_base_square", "train_l_room_both_ways", "--allow-lookalikes", "--episodes", "6", "--envs", "2",
                  "--rollout", "5", "--teacher-coef", "1", "--safe-teacher", "--pg-coef", "0", "--teacher-drive", "1",
                  "1000000", "--out", run.string()});
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  std::map<std::string, int> per_scenario;
  for (const auto& e : follow::reward::read_episode_csv((run / "episodes.csv").string()).episodes)
    ++per_scenario[e.id.scenario];
  EXPECT_GE(per_scenario["train_base_square"], 1) << "no episode of the first scenario";
  EXPECT_GE(per_scenario["train_l_room_both_ways"], 1) << "no episode of the second scenario";
  EXPECT_EQ(per_scenario.size(), 2u);
  const std::string config = slurp(run / "config.json");
  EXPECT_NE(config.find("\"scenario\":\"train_base_square+train_l_room_both_ways\""), std::string::npos) << config;
  EXPECT_NE(config.find("train_l_room_both_ways.yaml\"]"), std::string::npos) << config;
  const auto worlds = follow::a2c::read_training_options((run / "agent_config.json").string()).teacher_worlds;
  ASSERT_EQ(worlds.size(), 2u);
  EXPECT_NE(worlds[0].find("/training_room.world"), std::string::npos) << worlds[0];
  EXPECT_NE(worlds[1].find("/training_l_room.world"), std::string::npos) << worlds[1];
}

// Training on a procedural family's train split: the worlds are generated into the run
// directory, and every episode plays one drawn from them, its world switched in each
// environment's nodes, the safe teacher keeping clear of that episode's own world.
TEST_F(Training, EachEpisodePlaysAWorldDrawnFromTheFamilysTrainSplit) {
  const auto run = dir_ / "train";
  auto t = start({"train", "--train-worlds", "3", "--episodes", "8", "--envs", "2", "--rollout", "5", "--teacher-coef",
                  "1", "--safe-teacher", "--pg-coef", "0", "--teacher-drive", "1", "1000000", "--out", run.string()});
  const auto st = t.wait_for(280s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(run / "logs" / "policy.log");
  for (const char* w : {"rooms-v1-0", "rooms-v1-1", "rooms-v1-2"})
    EXPECT_TRUE(fs::exists(run / "worlds" / (std::string(w) + ".yaml"))) << w;
  const std::string pool = slurp(run / "pool.txt");
  EXPECT_NE(pool.find("rooms-v1-2.yaml"), std::string::npos) << pool;
  const std::string config = slurp(run / "config.json");
  EXPECT_NE(config.find("\"scenario\":\"rooms-v1-train-3\""), std::string::npos) << config;
  EXPECT_NE(config.find("pool.txt"), std::string::npos) << config;
  EXPECT_EQ(follow::a2c::read_training_options((run / "agent_config.json").string()).teacher_pool,
            fs::absolute(run / "pool.txt").string());
  std::map<std::string, int> per_world;
  for (const auto& e : follow::reward::read_episode_csv((run / "episodes.csv").string()).episodes)
    ++per_world[e.id.scenario];
  EXPECT_GE(per_world.size(), 2u) << "8 episodes drawn from 3 worlds all played one";
  const std::string sims = slurp(run / "logs" / "sim_bridge_env0.log") + slurp(run / "logs" / "sim_bridge_env1.log");
  for (const auto& [world, n] : per_world) {
    EXPECT_TRUE(world == "rooms-v1-0" || world == "rooms-v1-1" || world == "rooms-v1-2") << world;
    // The environments start in the first world; any other was switched to.
    if (world != "rooms-v1-0") {
      EXPECT_NE(sims.find("plays scenario " + world), std::string::npos) << world << " never played:\n" << sims;
    }
  }
  EXPECT_EQ(sims.find("rejected"), std::string::npos) << sims;
}

// A staged recipe (imitation-a2c, L3N-FT's: imitation, imitation on standardised frames, then A2C):
// each stage a train run of its own under the recipe's directory, each resumed from the
// last checkpoint of the one before on the same worlds, the teacher decayed over the last
// stage's own steps; run again, it trains nothing twice.
TEST_F(Training, AStagedRecipeResumesEachStageFromTheOneBefore) {
  const auto run = dir_ / "recipe";
  const auto train = [&](const fs::path& log) {
    follow::proc::SpawnOptions o;
    o.env = {"ROS_LOCALHOST_ONLY=1"};
    o.log_file = log.string();
    return follow::proc::Child({ORCHESTRATOR, "train", "--recipe", "imitation-a2c", "--steps", "300", "--train-worlds", "2",
                                "--envs", "2", "--rollout", "5", "--out", run.string()},
                               o);
  };
  fs::create_directories(dir_);
  auto t = train(dir_ / "first.log");
  const auto st = t.wait_for(360s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish") << slurp(dir_ / "first.log");
  const std::string out = slurp(dir_ / "first.log");
  // 300 steps shared as 700,000 / 200,000 / 120,000.
  EXPECT_NE(out.find("stage 1 of 3, imitation: 206 steps"), std::string::npos) << out;
  EXPECT_NE(out.find("stage 2 of 3, imitation-frame-norm: 59 steps"), std::string::npos) << out;
  EXPECT_NE(out.find("stage 3 of 3, a2c: 35 steps"), std::string::npos) << out;
  EXPECT_NE(out.find("(imitation then imitation+A2C)"), std::string::npos) << out;
  const auto first = follow::a2c::read_training_options((run / "imitation" / "agent_config.json").string());
  const auto middle = follow::a2c::read_training_options((run / "imitation-frame-norm" / "agent_config.json").string());
  const auto last = follow::a2c::read_training_options((run / "a2c" / "agent_config.json").string());
  EXPECT_EQ(first.a2c.pg_coef, 0.0f);
  EXPECT_FALSE(first.frame_norm);
  EXPECT_TRUE(first.resume.empty());
  EXPECT_EQ(middle.a2c.pg_coef, 0.0f);
  EXPECT_TRUE(middle.frame_norm);
  EXPECT_EQ(fs::weakly_canonical(middle.resume), fs::weakly_canonical(run / "imitation" / "agent" / "latest.pt"));
  EXPECT_GT(last.a2c.pg_coef, 0.0f);
  EXPECT_TRUE(last.a2c.value_norm);
  EXPECT_TRUE(last.frame_norm);
  EXPECT_EQ(fs::weakly_canonical(last.resume),
            fs::weakly_canonical(run / "imitation-frame-norm" / "agent" / "latest.pt"));
  const auto after_first = counter(run / "imitation" / "agent" / "latest.json", "env_steps");
  const auto before = counter(run / "imitation-frame-norm" / "agent" / "latest.json", "env_steps");
  const auto after = counter(run / "a2c" / "agent" / "latest.json", "env_steps");
  EXPECT_GE(after_first, 206u);
  EXPECT_GE(before, after_first + 59) << "each stage counts on from the one before";
  EXPECT_GE(after, before + 35);
  EXPECT_EQ(slurp(run / "a2c" / "worlds" / "index.csv"), slurp(run / "imitation" / "worlds" / "index.csv"));
  const std::string record = slurp(run / "stages.json");
  EXPECT_NE(record.find("--teacher-decay " + std::to_string(before + 7) + " " + std::to_string(before + 35)),
            std::string::npos)
      << record;
  EXPECT_TRUE(fs::exists(run / "a2c" / "agent" / "policy.pt"));
  // Each run's config names what it trains by.
  EXPECT_NE(slurp(run / "imitation-frame-norm" / "config.json").find("\"policy\":\"imitation\""), std::string::npos);
  EXPECT_NE(slurp(run / "a2c" / "config.json").find("\"policy\":\"imitation+A2C\""), std::string::npos);

  // Again: both stages are done, nothing is trained, nothing is lost.
  auto again = train(dir_ / "again.log");
  const auto sa = again.wait_for(60s);
  ASSERT_TRUE(sa && sa->ok()) << (sa ? sa->describe() : "did not finish") << slurp(dir_ / "again.log");
  EXPECT_NE(slurp(dir_ / "again.log").find("stage 3 of 3, a2c: finished by an earlier run"), std::string::npos)
      << slurp(dir_ / "again.log");
  EXPECT_EQ(counter(run / "a2c" / "agent" / "latest.json", "env_steps"), after);

  // A stage an earlier run left unfinished is named, and nothing starts.
  fs::remove(run / "stages.json");
  auto unfinished = train(dir_ / "unfinished.log");
  const auto su = unfinished.wait_for(60s);
  ASSERT_TRUE(su.has_value());
  EXPECT_EQ(su->code, 2);
  EXPECT_NE(slurp(dir_ / "unfinished.log").find((run / "imitation").string() + ": a stage an earlier run left unfinished"),
            std::string::npos)
      << slurp(dir_ / "unfinished.log");
  EXPECT_EQ(counter(run / "a2c" / "agent" / "latest.json", "env_steps"), after);
}

// A validation world is for choosing between runs: it is refused as training data.
TEST_F(Training, AValidationWorldIsNotTrainedOn) {
  follow::proc::Child gen({FOLLOW_SCENARIOS, "generate", "rooms-v1", "--split", "validation", "--count", "1", "--out",
                           (dir_ / "val").string()});
  const auto g = gen.wait_for(120s);
  ASSERT_TRUE(g && g->ok()) << (g ? g->describe() : "did not finish");
  auto t = start({"train", (dir_ / "val" / "rooms-v1-10000.yaml").string(), "--episodes", "2", "--out",
                  (dir_ / "train").string()});
  const auto st = t.wait_for(60s);
  ASSERT_TRUE(st.has_value());
  EXPECT_NE(st->code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "train" / "episodes.csv"));
}

TEST_F(Training, AKilledLearnerGoesOnFromItsLastCheckpoint) {
  const auto run = dir_ / "train";
  auto t = start({"train", "--recipe", "paper", "--episodes", "30", "--envs", "2", "--rollout", "5", "--checkpoint-every", "3",
                  "--stall-timeout", "15", "--out", run.string()});
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  bool killed = false;
  while (!killed && std::chrono::steady_clock::now() < deadline) {
    if (counter(run / "agent" / "latest.json", "episodes") >= 6)
      for (pid_t p : children_named(t.pid(), "a2c_agent")) killed = ::kill(p, SIGKILL) == 0;
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(killed) << "no checkpoint with 6 episodes, or no learner to kill";
  const auto st = t.wait_for(240s);
  ASSERT_TRUE(st && st->ok()) << (st ? st->describe() : "did not finish");
  EXPECT_NE(slurp(run / "logs" / "policy.log").find("a2c_agent: resumed"), std::string::npos)
      << slurp(run / "logs" / "policy.log");
  EXPECT_NE(slurp(run / "run_log.jsonl").find("\"node\":\"policy\""), std::string::npos);
  EXPECT_GE(counter(run / "agent" / "latest.json", "episodes"), 6u);
}

}  // namespace
