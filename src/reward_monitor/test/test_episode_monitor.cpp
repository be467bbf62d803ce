#include <gtest/gtest.h>

#include "reward_monitor/episode_monitor.hpp"

namespace follow::reward {
namespace {

constexpr SimTime kStep = 500'000'000;

void feed(EpisodeMonitor& m, SimTime t, Pose2 robot, Pose2 person, Contact c = Contact::kNone) {
  m.parts().add_robot(t, robot);
  m.parts().add_person(t, person);
  m.parts().add_contact(t, c);
}

TEST(EpisodeMonitor, InitialStateIsNotJudgedThenEveryStepIs) {
  MonitorParams p;
  p.termination.max_steps = 3;
  EpisodeMonitor m(p);
  m.reset({7, 0, 99, "base_square"});
  feed(m, 0, {0, 0, 0}, {2, 0, 0});
  const auto initial = m.poll();
  ASSERT_EQ(initial.size(), 1u);  // reported as step 0, not judged
  EXPECT_TRUE(initial[0].initial);
  EXPECT_EQ(initial[0].verdict.step, 0);
  EXPECT_DOUBLE_EQ(initial[0].terms.reward, 0.0);
  EXPECT_DOUBLE_EQ(initial[0].terms.distance, 2.0);
  EXPECT_EQ(m.state(), MonitorState::kRunning);
  feed(m, kStep, {0, 0, 0}, {3, 0, 0});
  feed(m, 2 * kStep, {0, 0, 0}, {2, 0, 0});
  auto out = m.poll();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].terms.reward, 5.0);
  EXPECT_EQ(out[0].verdict.step, 1);
  EXPECT_DOUBLE_EQ(out[1].terms.reward, 10.0);
  EXPECT_FALSE(out[1].metrics.has_value());
  feed(m, 3 * kStep, {0, 0, 0}, {2, 0, 0});
  out = m.poll();
  ASSERT_EQ(out.size(), 1u);
  ASSERT_TRUE(out[0].metrics.has_value());
  EXPECT_EQ(out[0].metrics->id.episode, 7u);
  EXPECT_DOUBLE_EQ(out[0].metrics->accumulated_reward, 25.0);
  EXPECT_EQ(out[0].metrics->length, 3);
  EXPECT_EQ(m.state(), MonitorState::kFinished);
  feed(m, 4 * kStep, {0, 0, 0}, {2, 0, 0});
  EXPECT_TRUE(m.poll().empty());  // nothing after the end
}

TEST(EpisodeMonitor, ResetForgetsTheLastEpisode) {
  EpisodeMonitor m({});
  m.reset({0, 0, 1, "s"});
  feed(m, 0, {}, {2, 0, 0});
  feed(m, kStep, {}, {2, 0, 0}, Contact::kPerson);
  auto out = m.poll();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].verdict.cause, Cause::kCollisionPerson);
  m.reset({1, 0, 2, "s"});
  feed(m, 0, {}, {2, 0, 0});
  feed(m, kStep, {}, {2, 0, 0});
  out = m.poll();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].verdict.step, 1);
  EXPECT_EQ(out[1].verdict.status, Status::kRunning);
}

TEST(EpisodeMonitor, NothingIsJudgedBeforeAReset) {
  EpisodeMonitor m({});
  feed(m, 0, {}, {2, 0, 0});
  feed(m, kStep, {}, {2, 0, 0});
  EXPECT_TRUE(m.poll().empty());
  EXPECT_EQ(m.state(), MonitorState::kIdle);
}

}  // namespace
}  // namespace follow::reward
