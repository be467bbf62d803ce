// `orchestrator bench` end to end, at its smallest: every tool it times runs, every run
// through the graph finishes, and bench.json holds each figure and ratio it prints. The
// figures themselves are not judged here (a timed test on a shared machine says nothing);
// this test only keeps the bench from breaking when what it runs changes.
#include <nlohmann/json.hpp>

#include <cmath>

#include "orchestrator_fixture.hpp"

namespace {

using namespace follow::testing;
using Json = nlohmann::json;

TEST_F(Orchestrator, TheBenchRunsEveryPartAndWritesEveryFigure) {
  auto run = start({"bench", "--episodes", "1", "--envs", "1", "--train-steps", "200", "--out", dir_.string()});
  const auto status = run.wait_for(280s);
  ASSERT_TRUE(status.has_value()) << "the bench did not finish";
  ASSERT_TRUE(status->ok()) << status->describe();
  const Json bench = Json::parse(slurp(dir_ / "bench.json"), nullptr, false);
  ASSERT_TRUE(bench.is_object()) << "bench.json is not JSON";

  for (const char* ratio : {"training_over_learner", "synchronous_training_over_learner", "evaluation_over_oracle",
                            "update_over_gemm_peak", "training_ceiling", "evaluation_ceiling"}) {
    ASSERT_TRUE(bench.at("ratios").contains(ratio)) << ratio;
    const double v = bench.at("ratios").at(ratio).get<double>();
    EXPECT_TRUE(std::isfinite(v) && v > 0.0) << ratio << " = " << v;
  }
  for (const char* rate : {"training_steps_per_s", "synchronous_training_steps_per_s", "policy_graph_steps_per_s",
                           "in_process_steps_per_s", "peak_rss_mib"})
    EXPECT_GT(bench.at(rate).get<double>(), 0.0) << rate;
  // The oracle graph at the counts asked for, and at 4, which the evaluation ratio needs.
  std::vector<int> counts;
  for (const auto& g : bench.at("graph")) counts.push_back(g.at("envs").get<int>());
  EXPECT_EQ(counts, (std::vector<int>{1, 4}));
  // Each node's CPU a step, read from /proc, for the runs the ceilings come from.
  for (const char* cpu : {"training_cpu_ms_per_step", "policy_graph_cpu_ms_per_step"})
    for (const char* node : {"sim_bridge", "actor_driver", "reward_monitor", "policy", "all"})
      EXPECT_TRUE(bench.at(cpu).contains(node)) << cpu << " lacks " << node;
  // Training timed the paper's A2C on its room, not the default recipe's generated worlds.
  for (const char* train : {"train", "train-synchronous"}) {
    EXPECT_TRUE(fs::exists(dir_ / train / "throughput.json")) << train;
    EXPECT_FALSE(fs::exists(dir_ / train / "worlds")) << train;
    EXPECT_NE(slurp(dir_ / train / "config.json").find("train_base_square"), std::string::npos) << train;
  }
}

}  // namespace
