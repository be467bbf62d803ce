#include <gtest/gtest.h>

#include "reward_monitor/metrics.hpp"

namespace follow::reward {
namespace {

TEST(Metrics, HandComputedEpisode) {
  TerminationParams tp;
  tp.max_steps = 6;
  EpisodeJudge judge(tp);
  MetricsAccumulator acc;
  acc.reset({3, 1, 42, "base_square"});
  // distance, bearing(deg): in band, too close, lost x2 (behind), seen again far, in band
  const double dist[] = {2.0, 0.7, 2.0, 2.0, 3.0, 1.5};
  const double bear[] = {0.0, 0.0, 180.0, 180.0, 10.0, 0.0};
  double reward_sum = 0;
  for (int i = 0; i < 6; ++i) {
    RewardTerms t;
    t.distance = dist[i];
    t.bearing = bear[i] * M_PI / 180.0;
    t.reward = 1.0 + i;
    reward_sum += t.reward;
    acc.add(t, judge.judge(t, Contact::kNone));
  }
  const EpisodeMetrics m = acc.result();
  EXPECT_EQ(m.id.episode, 3u);
  EXPECT_EQ(m.id.attempt, 1u);
  EXPECT_EQ(m.id.scenario, "base_square");
  EXPECT_DOUBLE_EQ(m.accumulated_reward, reward_sum);
  EXPECT_EQ(m.length, 6);
  EXPECT_FALSE(m.failed);
  EXPECT_EQ(m.cause, Cause::kStepLimit);
  // |d - 2|: 0, 1.3, 0, 0, 1, 0.5 -> 2.8 / 6
  EXPECT_NEAR(m.mean_distance_error, 2.8 / 6, 1e-12);
  EXPECT_NEAR(m.in_view_fraction, 4.0 / 6, 1e-12);
  EXPECT_NEAR(m.in_band_fraction, 2.0 / 6, 1e-12);  // 2.0 and 1.5 (3.0 is out, 0.7 is out)
  EXPECT_DOUBLE_EQ(m.closest_approach, 0.7);
  EXPECT_EQ(m.steps_too_close, 1);
  EXPECT_EQ(m.reacquisitions, 1);
  EXPECT_DOUBLE_EQ(m.mean_reacquire_steps, 2.0);
  EXPECT_EQ(m.max_reacquire_steps, 2);
}

TEST(Metrics, FailureIsRecordedWithItsCause) {
  EpisodeJudge judge({});
  MetricsAccumulator acc;
  acc.reset({0, 0, 1, "s"});
  RewardTerms t;
  t.distance = 2.0;
  acc.add(t, judge.judge(t, Contact::kObstacle));
  const EpisodeMetrics m = acc.result();
  EXPECT_TRUE(m.failed);
  EXPECT_EQ(m.cause, Cause::kCollisionObstacle);
  EXPECT_EQ(m.length, 1);
}

}  // namespace
}  // namespace follow::reward
