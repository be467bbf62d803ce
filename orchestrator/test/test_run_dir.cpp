// The run directory's files: written and read back by one reader each; a bad file fails
// with one line naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "orchestrator/run_dir.hpp"

namespace follow::orchestrator {
namespace {

namespace fs = std::filesystem;

class RunDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("follow_run_dir_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string error_of_config() {
    try {
      read_config(dir_);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
};

TEST_F(RunDir, ConfigRoundTripsWithQuotesInNames) {
  RunConfig c;
  c.scenario = "a+b";
  c.scenario_file = "/x/a \"quoted\".yaml";
  c.world = "/x/a.world";
  c.policy = "a2c:follow_a2c.pt (sampled)";
  c.episodes = 7;
  c.envs = 3;
  c.seed = 18446744073709551615ull;
  c.realtime = 1.5;
  c.domain = 142;
  c.mix = {"/x/a \"quoted\".yaml", "/x/b.yaml"};
  write_config(dir_, c);
  EXPECT_FALSE(fs::exists(dir_ / "config.json.tmp"));
  const RunConfig r = read_config(dir_);
  EXPECT_EQ(r.scenario, c.scenario);
  EXPECT_EQ(r.scenario_file, c.scenario_file);
  EXPECT_EQ(r.policy, c.policy);
  EXPECT_EQ(r.episodes, 7);
  EXPECT_EQ(r.envs, 3);
  EXPECT_EQ(r.seed, c.seed);
  EXPECT_DOUBLE_EQ(r.realtime, 1.5);
  EXPECT_EQ(r.domain, 142);
  EXPECT_EQ(r.mix, c.mix);
}

TEST_F(RunDir, ABadConfigNamesTheFileAndTheKey) {
  const std::string file = (dir_ / "config.json").string();
  EXPECT_EQ(error_of_config(), file + ": cannot read");
  std::ofstream(dir_ / "config.json") << "{\"scenario\":";
  EXPECT_EQ(error_of_config().rfind(file + ": not JSON", 0), 0u);
  std::ofstream(dir_ / "config.json") << "{\"scenario\":\"x\"}";
  EXPECT_EQ(error_of_config(), file + ": no \"scenario_file\" (not a run directory?)");
  std::ofstream(dir_ / "config.json") << "{\"scenario\":3}";
  EXPECT_EQ(error_of_config(), file + ": \"scenario\" is number, not what a run writes");
}

TEST_F(RunDir, RetriesAreCountedFromTheRunLogAndACutLastLineIsForgiven) {
  {
    RunLog log(dir_ / "run_log.jsonl");
    log.retry("/env0", 3, 0, "sim_bridge", "killed by signal 9 \"quoted\"");
    log.restart("policy", "exited with status 1");
    log.episode("/env0", 3, 1, 120, false, 812.5);
    log.retry("/env1", 4, 0, "", "stalled, no step for 60 s");
  }
  const std::string file = (dir_ / "run_log.jsonl").string();
  EXPECT_EQ(count_retries(file), 2);
  std::ofstream(file, std::ios::app) << "{\"event\":\"retry\",\"env";  // the run was killed mid-line
  EXPECT_EQ(count_retries(file), 2);
  std::ofstream(file, std::ios::app) << "\n{\"event\":\"retry\"}\n";
  try {
    count_retries(file);
    FAIL() << "a broken line before the last must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), file + ":5: not a JSON object");
  }
  EXPECT_EQ(count_retries((dir_ / "none.jsonl").string()), 0);
}

TEST_F(RunDir, ThroughputAndCheckpointCounters) {
  Throughput t;
  t.envs = 2;
  t.episodes = 10;
  t.steps = 1200;
  t.seconds = 4.0;
  EXPECT_TRUE((write_throughput(dir_, t), read_cpu_ms_per_step(dir_).empty())) << "no CPU times, none read";
  t.cpu_seconds = {{"sim_bridge", 1.2}, {"policy", 2.4}};
  t.cores = 2;
  write_throughput(dir_, t);
  EXPECT_DOUBLE_EQ(read_steps_per_second(dir_), 300.0);
  const auto cpu = read_cpu_ms_per_step(dir_);
  EXPECT_DOUBLE_EQ(cpu.at("sim_bridge"), 1.0);
  EXPECT_DOUBLE_EQ(cpu.at("policy"), 2.0);
  EXPECT_DOUBLE_EQ(cpu.at("all"), 3.0);
  std::ofstream(dir_ / "latest.json") << "{\"episodes\":57,\"env_steps\":9000,\"updates\":56}\n";
  EXPECT_EQ(checkpoint_episodes((dir_ / "latest.pt").string()), 57u);
  EXPECT_EQ(checkpoint_steps((dir_ / "latest.pt").string()), 9000u);
  std::ofstream(dir_ / "latest.json") << "{\"env_steps\":9000}\n";
  EXPECT_THROW(checkpoint_episodes((dir_ / "latest.pt").string()), std::runtime_error);
  std::ofstream(dir_ / "latest.json") << "{\"episodes\":57}\n";
  EXPECT_THROW(checkpoint_steps((dir_ / "latest.pt").string()), std::runtime_error);
}

TEST_F(RunDir, AStagedRecipesRecordRoundTripsAndNamesItsRecipe) {
  const fs::path file = dir_ / "stages.json";
  EXPECT_TRUE(read_stages(file, "imitation-a2c").empty()) << "no file, no stage finished";
  write_stages(file, "imitation-a2c", {{"imitation", "runs/r/imitation", "orchestrator train --steps 10", 234}});
  const auto back = read_stages(file, "imitation-a2c");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, "imitation");
  EXPECT_EQ(back[0].out, "runs/r/imitation");
  EXPECT_EQ(back[0].command, "orchestrator train --steps 10");
  EXPECT_EQ(back[0].env_steps, 234u);
  try {
    read_stages(file, "paper");
    ADD_FAILURE() << "another recipe's record was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  std::ofstream(file) << "{\"recipe\":\"imitation-a2c\",\"stages\":[{\"name\":\"imitation\"}]}\n";
  EXPECT_THROW(read_stages(file, "imitation-a2c"), std::runtime_error);
  std::ofstream(file) << "not json\n";
  EXPECT_THROW(read_stages(file, "imitation-a2c"), std::runtime_error);
}

}  // namespace
}  // namespace follow::orchestrator
