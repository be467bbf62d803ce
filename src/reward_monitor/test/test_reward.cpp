#include <gtest/gtest.h>

#include <cmath>

#include "reward_monitor/reward.hpp"

namespace follow::reward {
namespace {

constexpr double kEps = 1e-12;

TEST(Reward, PersonTwoMetresStraightAheadGivesA) {
  const RewardTerms t = compute_reward({}, {0, 0, 0}, {2, 0, 0});
  EXPECT_NEAR(t.reward, 10.0, kEps);
  EXPECT_NEAR(t.constant_term, 10.0, kEps);
  EXPECT_NEAR(t.distance_term, 0.0, kEps);
  EXPECT_NEAR(t.angle_term, 0.0, kEps);
  EXPECT_NEAR(t.distance, 2.0, kEps);
  EXPECT_NEAR(t.bearing, 0.0, kEps);
}

TEST(Reward, ThreeMetresAheadGivesAMinusB) {
  const RewardTerms t = compute_reward({}, {0, 0, 0}, {3, 0, 0});
  EXPECT_NEAR(t.reward, 10.0 - 5.0, kEps);
  EXPECT_NEAR(t.distance_term, -5.0, kEps);
}

TEST(Reward, TwoMetresAtHalfARadianGivesAMinusFive) {
  const RewardTerms t = compute_reward({}, {0, 0, 0}, {2 * std::cos(0.5), 2 * std::sin(0.5), 0});
  EXPECT_NEAR(t.reward, 10.0 - 5.0, 1e-9);
  EXPECT_NEAR(t.angle_term, -5.0, 1e-9);
  EXPECT_NEAR(t.alpha, 0.5, 1e-12);
  // The same angle to the right costs the same.
  const RewardTerms r = compute_reward({}, {0, 0, 0}, {2 * std::cos(0.5), -2 * std::sin(0.5), 0});
  EXPECT_NEAR(r.reward, 5.0, 1e-9);
  EXPECT_NEAR(r.bearing, -0.5, 1e-12);
}

TEST(Reward, PersonPositionIsTakenInTheRobotFrame) {
  // Robot at (1, 1) facing +y; person at (1, 3): 2 m straight ahead of it.
  const RewardTerms t = compute_reward({}, {1, 1, M_PI / 2}, {1, 3, 1.0});
  EXPECT_NEAR(t.reward, 10.0, 1e-9);
  // Person at (0, 1): 1 m to the robot's left, bearing +pi/2.
  const RewardTerms l = compute_reward({}, {1, 1, M_PI / 2}, {0, 1, 0});
  EXPECT_NEAR(l.bearing, M_PI / 2, 1e-12);
  EXPECT_NEAR(l.reward, 10.0 - 5.0 * 1.0 - 10.0 * M_PI / 2, 1e-9);
}

TEST(Reward, HeadingDifferenceReadingUsesTheYaws) {
  RewardParams p;
  p.alpha = AlphaMode::kHeadingDifference;
  const RewardTerms t = compute_reward(p, {0, 0, 0.1}, {2 * std::cos(0.1), 2 * std::sin(0.1), 0.4});
  EXPECT_NEAR(t.alpha, 0.3, 1e-12);
  EXPECT_NEAR(t.bearing, 0.0, 1e-12);
  EXPECT_NEAR(t.reward, 10.0 - 3.0, 1e-9);
  // The default reading, on the same poses, sees the person straight ahead.
  EXPECT_NEAR(compute_reward({}, {0, 0, 0.1}, {2 * std::cos(0.1), 2 * std::sin(0.1), 0.4}).reward, 10.0, 1e-9);
  // Heading difference wraps: yaws of +3 and -3 rad differ by 2 pi - 6.
  const RewardTerms w = compute_reward(p, {0, 0, 3.0}, {-2, 0, -3.0});
  EXPECT_NEAR(w.alpha, 2 * M_PI - 6.0, 1e-12);
}

TEST(Reward, ParametersComeFromTheCaller) {
  RewardParams p;
  p.A = 1;
  p.B = 2;
  p.C = 3;
  p.d = 1;
  const RewardTerms t = compute_reward(p, {0, 0, 0}, {3 * std::cos(0.2), 3 * std::sin(0.2), 0});
  EXPECT_NEAR(t.reward, 1 - 2 * 4 - 3 * 0.2, 1e-9);
}

TEST(Reward, WrapAngleAndModeNames) {
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-15);
  EXPECT_EQ(parse_alpha_mode("bearing"), AlphaMode::kBearing);
  EXPECT_EQ(parse_alpha_mode("heading"), AlphaMode::kHeadingDifference);
  EXPECT_THROW(parse_alpha_mode("yaw"), std::invalid_argument);
}

}  // namespace
}  // namespace follow::reward
