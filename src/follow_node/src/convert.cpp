#include "follow_node/convert.hpp"

#include <cmath>

namespace follow::node {

std::int64_t to_ns(const builtin_interfaces::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000 + static_cast<std::int64_t>(t.nanosec());
}

builtin_interfaces::msg::Time to_time(std::int64_t ns) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(ns / 1'000'000'000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
  return t;
}

double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

episode::Pose2 pose2_of(const geometry_msgs::msg::Pose& pose) {
  return {pose.position().x(), pose.position().y(), yaw_of(pose.orientation())};
}

geometry_msgs::msg::Quaternion from_yaw(double yaw) {
  geometry_msgs::msg::Quaternion q;
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(0.5 * yaw));
  q.w(std::cos(0.5 * yaw));
  return q;
}

bool is_valid(const geometry_msgs::msg::Pose& pose) {
  const auto& p = pose.position();
  const auto& q = pose.orientation();
  for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()})
    if (!std::isfinite(v)) return false;
  const double norm = std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w());
  return std::abs(norm - 1.0) < 1e-3;
}

}  // namespace follow::node
