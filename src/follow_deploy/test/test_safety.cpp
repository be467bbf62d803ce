// Each rule of the safety layer on a clock handed in: stale frames, e-stop, speed and
// acceleration limits under random and adversarial policy outputs, ramping, the person-lost
// search, shutdown.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "follow_deploy/safety.hpp"

namespace {

using follow::deploy::Between;
using follow::deploy::check_options;
using follow::deploy::SafetyLayer;
using follow::deploy::SafetyOptions;
using follow::deploy::SafetyState;
using follow::deploy::Twist2;

constexpr double kPublish = 0.05;  // 20 Hz
constexpr std::int64_t kNs = 1000000000LL;

std::int64_t stamp(double t) { return static_cast<std::int64_t>(std::llround(t * kNs)); }

bool zero(const Twist2& t) { return t.linear == 0.0 && t.angular == 0.0; }

// Frames every 0.1 s and a policy step each control period, driving forward, until `until`.
void drive(SafetyLayer& s, double from, double until, Twist2 target = {0.8, 0.0}) {
  double next_step = from;
  for (double t = from; t < until - 1e-9; t += kPublish) {
    if (std::fmod(std::round(t * 1000), 100.0) == 0) s.frame(t, stamp(t));
    if (t >= next_step - 1e-9) {
      s.policy(t, target);
      s.person(true, 0.1);
      next_step += s.options().control_period;
    }
    s.command(t);
  }
}

TEST(Safety, NoFreshFrameForTheTimeoutStopsAtOnceAndOnlyFreshFramesResume) {
  SafetyOptions o;  // period 0.5, timeout 1.0, two fresh frames to resume
  SafetyLayer s(o);
  drive(s, 0.0, 2.0);
  EXPECT_EQ(s.state(), SafetyState::kFollowing);
  EXPECT_GT(s.command(2.0).linear, 0.5);
  // The last frame came at 1.9 s. Until 2.9 s the command goes on; after, it is zero.
  double first_zero = -1;
  for (double t = 2.0; t < 4.0; t += kPublish) {
    const Twist2 c = s.command(t);
    if (zero(c) && first_zero < 0) first_zero = t;
    if (first_zero >= 0) {
      EXPECT_TRUE(zero(c)) << t;
    }
  }
  EXPECT_GT(first_zero, 2.9 - 1e-9);
  EXPECT_LE(first_zero, 2.9 + kPublish + 1e-9);
  EXPECT_EQ(s.state(), SafetyState::kStopped);
  EXPECT_EQ(s.reason(), "frames stale");
  // One fresh frame and a policy step are not enough; two frames and a step are.
  s.frame(4.0, stamp(4.0));
  s.policy(4.0, {0.8, 0.0});
  EXPECT_TRUE(zero(s.command(4.05)));
  s.frame(4.1, stamp(4.1));
  EXPECT_TRUE(zero(s.command(4.15)));  // no policy step on the fresh frames yet
  s.policy(4.2, {0.8, 0.0});
  EXPECT_GT(s.command(4.25).linear, 0.0);
  EXPECT_EQ(s.state(), SafetyState::kFollowing);
}

TEST(Safety, AFrameWhoseStampDoesNotAdvanceIsNotFresh) {
  SafetyOptions o;
  SafetyLayer s(o);
  drive(s, 0.0, 1.0);
  // A driver stuck on one frame keeps sending it: received, but stale by its stamp.
  for (double t = 1.0; t < 3.0; t += 0.1) EXPECT_FALSE(s.frame(t, stamp(0.9)));
  EXPECT_FALSE(s.frame(3.0, stamp(0.5)));  // an older one
  EXPECT_TRUE(zero(s.command(3.0)));
  EXPECT_EQ(s.reason(), "frames stale");
  EXPECT_EQ(s.stale_stamps(), 21u);
}

TEST(Safety, WithClocksInStepAFrameOlderThanTheMaximumAgeIsNotFresh) {
  SafetyOptions o;
  o.max_frame_age = 0.3;
  SafetyLayer s(o);
  EXPECT_TRUE(s.frame(0.0, stamp(0.0), 0.05));
  EXPECT_FALSE(s.frame(0.1, stamp(0.1), 0.31));  // newer than the last, but delivered late
  EXPECT_TRUE(s.frame(0.2, stamp(0.2), std::numeric_limits<double>::quiet_NaN()));  // age unknown: by stamp order
  o.max_frame_age = 0.0;  // not judged
  SafetyLayer t(o);
  EXPECT_TRUE(t.frame(0.0, stamp(0.0), 100.0));
}

TEST(Safety, EStopIsZeroAtOnceLatchesAndNeedsAnExplicitRelease) {
  SafetyLayer s(SafetyOptions{});
  drive(s, 0.0, 2.0);
  ASSERT_GT(s.command(2.0).linear, 0.5);
  s.estop(true);
  EXPECT_TRUE(zero(s.command(2.0)));  // no deceleration ramp: at once
  EXPECT_EQ(s.reason(), "e-stop");
  drive(s, 2.0, 5.0);  // frames and policy steps go on: still nothing moves
  EXPECT_TRUE(zero(s.command(5.0)));
  s.estop(true);  // said again: still latched
  EXPECT_TRUE(zero(s.command(5.05)));
  s.estop(false);
  drive(s, 5.1, 6.0);
  const Twist2 c = s.command(6.0);
  EXPECT_GT(c.linear, 0.0);
  EXPECT_EQ(s.state(), SafetyState::kFollowing);
}

TEST(Safety, LimitsHoldWhateverThePolicySaysAtWhateverTimes) {
  SafetyOptions o;
  o.limits.max_linear = 0.6;
  o.limits.max_reverse = 0.1;
  o.limits.max_angular = 0.5;
  o.limits.max_linear_accel = 0.8;
  o.limits.max_angular_accel = 1.5;
  for (const Between mode : {Between::kHold, Between::kRamp}) {
    o.between = mode;
    SafetyLayer s(o);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0), gap(0.0, 0.15);
    const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
    const Twist2 adversarial[] = {{1e9, -1e9}, {-1e9, 1e9}, {inf, -inf}, {nan, 0.3}, {0.3, nan}, {-inf, inf},
                                  {0.6, 0.5},  {-0.1, -0.5}, {5, 5}, {-5, -5}};
    double t = 0.0, last_t = 0.0;
    Twist2 last{};
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
      t += gap(rng);
      s.frame(t, stamp(t));
      if (i % 3 == 0) {
        const Twist2 target = i % 2 ? adversarial[(i / 3) % 10] : Twist2{u(rng) * 10, u(rng) * 10};
        s.policy(t, target);
      }
      const Twist2 c = s.command(t);
      ASSERT_TRUE(std::isfinite(c.linear) && std::isfinite(c.angular));
      ASSERT_LE(c.linear, 0.6 + 1e-12);
      ASSERT_GE(c.linear, -0.1 - 1e-12);
      ASSERT_LE(std::abs(c.angular), 0.5 + 1e-12);
      const double dt = std::min(t - last_t, o.max_accel_interval);
      ASSERT_LE(std::abs(c.linear - last.linear), 0.8 * dt + 1e-12) << "step " << i;
      ASSERT_LE(std::abs(c.angular - last.angular), 1.5 * dt + 1e-12) << "step " << i;
      last = c;
      last_t = t;
      ++checked;
    }
    EXPECT_EQ(checked, 20000);
    EXPECT_GT(s.non_finite_targets(), 0u);
  }
}

TEST(Safety, RampReachesTheNewTargetOverOnePeriod) {
  SafetyOptions o;
  o.between = Between::kRamp;
  o.limits.max_linear_accel = 100;  // the ramp alone shapes it
  SafetyLayer s(o);
  s.frame(0.0, stamp(0.0));
  s.policy(0.0, {0.0, 0.0});
  s.command(0.0);
  s.policy(0.0, {0.8, 0.0});
  EXPECT_NEAR(s.command(0.25).linear, 0.4, 1e-9);
  EXPECT_NEAR(s.command(0.5).linear, 0.8, 1e-9);
  EXPECT_NEAR(s.command(0.7).linear, 0.8, 1e-9);
}

TEST(Safety, APersonLostForKStepsIsSearchedForABoundedAngleThenTheRobotStops) {
  SafetyOptions o;
  o.lost_steps = 4;
  o.search_angle = 1.0;
  o.search_speed = 0.5;
  SafetyLayer s(o);
  drive(s, 0.0, 2.0);
  s.person(true, -0.3);  // last seen to the right
  double t = 2.0, turned = 0.0;
  Twist2 prev = s.command(t);
  bool searched = false, stopped = false;
  for (int step = 0; step < 40; ++step) {
    s.frame(t, stamp(t));
    s.policy(t, {0.8, 0.0});  // the policy would drive on: the layer does not
    s.person(false);
    for (int k = 0; k < 10; ++k) {
      t += kPublish;
      if (k == 5) s.frame(t, stamp(t));
      turned += std::abs(prev.angular) * kPublish;
      const Twist2 c = s.command(t);
      if (s.state() == SafetyState::kSearching) {
        searched = true;
        EXPECT_LE(c.angular, 0.0);  // toward where the person was
        EXPECT_LT(c.linear, 0.8);
      }
      if (s.state() == SafetyState::kStopped) {
        stopped = true;
        EXPECT_EQ(s.reason(), "person lost");
      }
      prev = c;
    }
    if (step < 3) {
      EXPECT_EQ(s.state(), SafetyState::kFollowing) << step;
    }
  }
  EXPECT_TRUE(searched);
  EXPECT_TRUE(stopped);
  EXPECT_TRUE(zero(prev));
  EXPECT_LE(turned, 1.05);
  EXPECT_GT(turned, 0.9);
  // Seen again: following.
  s.frame(t, stamp(t));
  s.policy(t, {0.8, 0.0});
  s.person(true, 0.0);
  s.command(t + kPublish);
  EXPECT_EQ(s.state(), SafetyState::kFollowing);
}

TEST(Safety, ShutdownIsZeroForGood) {
  SafetyLayer s(SafetyOptions{});
  drive(s, 0.0, 2.0);
  s.shutdown();
  EXPECT_TRUE(zero(s.command(2.0)));
  drive(s, 2.0, 3.0);
  EXPECT_TRUE(zero(s.command(3.0)));
  EXPECT_EQ(s.reason(), "shutdown");
}

TEST(Safety, NothingMovesBeforeAFrameAndAPolicyStep) {
  SafetyLayer s(SafetyOptions{});
  EXPECT_TRUE(zero(s.command(0.0)));
  EXPECT_EQ(s.state(), SafetyState::kWaiting);
  s.frame(0.1, stamp(0.1));
  EXPECT_TRUE(zero(s.command(0.1)));
  EXPECT_EQ(s.reason(), "no policy step yet");
}

TEST(Safety, BadOptionsAreNamed) {
  SafetyOptions o;
  EXPECT_EQ(check_options(o), "");
  o.limits.max_linear = 0;
  EXPECT_NE(check_options(o), "");
  o = {};
  o.frame_timeout = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(check_options(o), "");
  o = {};
  o.search_speed = 5;
  EXPECT_NE(check_options(o).find("search speed"), std::string::npos);
}

}  // namespace
