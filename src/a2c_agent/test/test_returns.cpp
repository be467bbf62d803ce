#include "a2c_agent/returns.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace follow::a2c {
namespace {

TEST(Returns, NStepReturnsBootstrapFromTheCritic) {
  // r = 1, 2, 3; V(s_3) = 10; gamma 0.5: R2 = 3 + 5 = 8, R1 = 2 + 4 = 6, R0 = 1 + 3 = 4.
  const auto R = n_step_returns({1, 2, 3}, {0, 0, 0}, {10}, 0.5f, 3, 1);
  EXPECT_EQ(R, (std::vector<float>{4, 6, 8}));
}

TEST(Returns, NothingIsBootstrappedAcrossATerminalStep) {
  // The episode ends with step 1: R1 = 2, R0 = 1 + 0.5 * 2 = 2; step 2 starts the next
  // episode and bootstraps as before: R2 = 3 + 5 = 8.
  const auto R = n_step_returns({1, 2, 3}, {0, 1, 0}, {10}, 0.5f, 3, 1);
  EXPECT_EQ(R, (std::vector<float>{2, 2, 8}));
  // Ending with the last step: the bootstrap value is not used at all.
  EXPECT_EQ(n_step_returns({1, 2, 3}, {0, 0, 1}, {10}, 0.5f, 3, 1), (std::vector<float>{2.75f, 3.5f, 3}));
}

TEST(Returns, EnvironmentsAreIndependentAndTimeMajor) {
  // Two environments, time-major: env 0 gets 1, 1 and V = 0; env 1 gets 0, 4 (done), V = 100.
  const auto R = n_step_returns({1, 0, 1, 4}, {0, 0, 0, 1}, {0, 100}, 0.9f, 2, 2);
  ASSERT_EQ(R.size(), 4u);
  EXPECT_FLOAT_EQ(R[2], 1.0f);        // env 0, t = 1
  EXPECT_FLOAT_EQ(R[0], 1.0f + 0.9f);  // env 0, t = 0
  EXPECT_FLOAT_EQ(R[3], 4.0f);        // env 1, t = 1: terminal
  EXPECT_FLOAT_EQ(R[1], 0.9f * 4.0f);  // env 1, t = 0
}

TEST(Returns, AdvantageIsReturnMinusValue) {
  EXPECT_EQ(advantages({4, 6, 8}, {1, 6, 10}), (std::vector<float>{3, 0, -2}));
}

TEST(Returns, MisShapedInputIsRefusedNamingTheShapes) {
  try {
    n_step_returns({1, 2}, {0, 0, 0}, {0}, 0.99f, 3, 1);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 x 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(advantages({1}, {1, 2}), std::invalid_argument);
}

TEST(LearningReward, ThePapersSettingIsEq1ScaledAndTheShapingIsLearningOnly) {
  const double none = -std::numeric_limits<double>::infinity();
  EXPECT_FLOAT_EQ(learning_reward(-35.0, true, none, 0.0, 0.1), -3.5f);  // the paper's: Eq. 1 as it is
  EXPECT_FLOAT_EQ(learning_reward(8.0, false, -5.0, 100.0, 0.1), 0.8f);
  EXPECT_FLOAT_EQ(learning_reward(-35.0, false, -5.0, 100.0, 0.1), -0.5f);  // raised to the floor
  EXPECT_FLOAT_EQ(learning_reward(-35.0, true, -5.0, 100.0, 0.1), -10.5f);  // a collision's last step
  EXPECT_FLOAT_EQ(learning_reward(6.0, true, -5.0, 100.0, 1.0), -94.0f);
}

}  // namespace
}  // namespace follow::a2c
