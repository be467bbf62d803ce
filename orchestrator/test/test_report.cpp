#include <gtest/gtest.h>

#include "orchestrator/report.hpp"

namespace follow::orchestrator {
namespace {

TEST(Wilson, HandComputedIntervals) {
  // 14 failures in 50 (the paper's 0.28): centre (0.28 + 1.92/50)/(1 + 3.84/50) ...
  const Interval i = wilson_interval(14, 50);
  EXPECT_NEAR(i.low, 0.1748, 1e-3);
  EXPECT_NEAR(i.high, 0.4171, 1e-3);
  const Interval none = wilson_interval(0, 50);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.0713, 1e-3);
  const Interval empty = wilson_interval(0, 0);
  EXPECT_DOUBLE_EQ(empty.high, 1.0);
}

TEST(Summary, CountsCausesAndMeans) {
  std::vector<reward::EpisodeMetrics> eps(4);
  eps[0].accumulated_reward = 100;
  eps[0].length = 150;
  eps[1].accumulated_reward = 50;
  eps[1].length = 20;
  eps[1].failed = true;
  eps[1].cause = reward::Cause::kPersonLost;
  eps[2].accumulated_reward = 10;
  eps[2].length = 10;
  eps[2].failed = true;
  eps[2].cause = reward::Cause::kCollisionWall;
  eps[3].accumulated_reward = 0;
  eps[3].length = 20;
  const RunSummary s = summarise("test_eight", "oracle", eps, 1);
  EXPECT_EQ(s.failures, 2);
  EXPECT_DOUBLE_EQ(s.failure_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_accumulated_reward, 40.0);
  EXPECT_DOUBLE_EQ(s.mean_length, 50.0);
  EXPECT_EQ(s.causes.at("person_lost"), 1);
  EXPECT_EQ(s.causes.at("collision_wall"), 1);
  const std::string md = to_markdown(s, "");
  EXPECT_NE(md.find("| test_eight | 4 | 0.50 |"), std::string::npos) << md;
  EXPECT_NE(to_json(s).find("\"failure_causes\":{\"collision_wall\":1,\"person_lost\":1}"), std::string::npos);
}

}  // namespace
}  // namespace follow::orchestrator
