#include <gtest/gtest.h>

#include <cmath>

#include "follow_node/convert.hpp"

namespace follow::node {
namespace {

TEST(Convert, TimeRoundTripsInNanoseconds) {
  const std::int64_t ns = 12'500'000'001;
  const auto t = to_time(ns);
  EXPECT_EQ(t.sec(), 12);
  EXPECT_EQ(t.nanosec(), 500'000'001u);
  EXPECT_EQ(to_ns(t), ns);
}

TEST(Convert, YawRoundTrips) {
  for (double yaw : {0.0, 0.3, -1.2, 3.1, -3.1}) EXPECT_NEAR(yaw_of(from_yaw(yaw)), yaw, 1e-12);
}

TEST(Convert, InvalidPosesAreCaught) {
  geometry_msgs::msg::Pose p;
  p.orientation() = from_yaw(0.2);
  EXPECT_TRUE(is_valid(p));
  p.position().x(std::nan(""));
  EXPECT_FALSE(is_valid(p));
  p.position().x(1.0);
  p.orientation().w(0.0);
  p.orientation().z(0.0);  // zero quaternion
  EXPECT_FALSE(is_valid(p));
}

}  // namespace
}  // namespace follow::node
