#include <gtest/gtest.h>

#include "reward_monitor/step_assembler.hpp"

namespace follow::reward {
namespace {

constexpr SimTime kStep = 500'000'000;  // 0.5 s

TEST(StepAssembler, PartsOfOneTimeMakeAStep) {
  StepAssembler a;
  a.add_robot(kStep, {1, 2, 0.5});
  a.add_person(kStep, {3, 2, 0});
  EXPECT_FALSE(a.pop().has_value());  // contacts still missing
  a.add_contact(kStep, Contact::kWall);
  const auto s = a.pop();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->time, kStep);
  EXPECT_DOUBLE_EQ(s->X_WR.x, 1);
  EXPECT_DOUBLE_EQ(s->X_WH.x, 3);
  EXPECT_EQ(s->contact, Contact::kWall);
  EXPECT_FALSE(a.pop().has_value());
}

TEST(StepAssembler, DifferentTimesAreNeverPaired) {
  StepAssembler a;
  a.add_robot(kStep, {});
  a.add_person(2 * kStep, {});
  a.add_contact(kStep, Contact::kNone);
  a.add_contact(2 * kStep, Contact::kNone);
  EXPECT_FALSE(a.pop().has_value());  // waits
  a.add_person(kStep, {});
  const auto first = a.pop();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->time, kStep);
  EXPECT_FALSE(a.pop().has_value());  // 2 * kStep still lacks the robot
  a.add_robot(2 * kStep, {});
  EXPECT_EQ(a.pop()->time, 2 * kStep);
  EXPECT_EQ(a.counts().incomplete_dropped, 0u);
}

TEST(StepAssembler, OvertakenAndStalePartsAreCountedNotUsed) {
  StepAssembler a;
  a.add_robot(kStep, {});  // its person pose never comes
  a.add_robot(2 * kStep, {});
  a.add_person(2 * kStep, {});
  a.add_contact(2 * kStep, Contact::kNone);
  EXPECT_EQ(a.pop()->time, 2 * kStep);
  EXPECT_EQ(a.counts().incomplete_dropped, 1u);
  a.add_person(kStep, {});  // too late
  EXPECT_EQ(a.counts().stale, 1u);
  a.add_robot(3 * kStep, {});
  a.add_robot(3 * kStep, {});
  EXPECT_EQ(a.counts().repeated, 1u);
  a.clear();
  a.add_person(kStep, {});  // a new episode starts its clock again
  EXPECT_EQ(a.pending(), 1u);
}

TEST(StepAssembler, PendingIsBounded) {
  StepAssembler a(4);
  for (int i = 1; i <= 10; ++i) a.add_robot(i * kStep, {});
  EXPECT_EQ(a.pending(), 4u);
  EXPECT_EQ(a.counts().overflow, 6u);
}

}  // namespace
}  // namespace follow::reward
