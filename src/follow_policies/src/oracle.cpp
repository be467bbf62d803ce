#include "follow_policies/oracle.hpp"

#include <cmath>

namespace follow::policies {

double bearing_to(const episode::Pose2& robot, const Eigen::Vector3d& person) {
  return std::remainder(std::atan2(person.y() - robot.y, person.x() - robot.x) - robot.yaw, 2 * M_PI);
}

int oracle_action(const episode::Pose2& robot, const Eigen::Vector3d& person, double distance, double turn_threshold) {
  const double bearing = bearing_to(robot, person);
  if (std::abs(bearing) > turn_threshold) return bearing > 0 ? 1 : 2;
  if (std::hypot(person.x() - robot.x, person.y() - robot.y) > distance) return 0;
  return bearing > 0 ? 1 : 2;
}

Eigen::Vector3d PersonLead::operator()(double t, const episode::Pose2& robot, const Eigen::Vector3d& now, bool start) {
  Eigen::Vector3d aim = now;
  if (lead_ > 0.0 && have_ && !start && t > t_) {
    const Eigen::Vector3d at(robot.x, robot.y, now.z());
    const double d = (now - at).norm();
    if (d <= distance_ && std::abs(bearing_to(robot, now)) <= turn_threshold_) {  // the rule's turn either way
      const Eigen::Vector3d ahead = now + (now - last_) * (lead_ / (t - t_));
      const double far = (ahead - at).norm();
      if (far > 1e-9) aim = at + (ahead - at) * (d / far);
    }
  }
  have_ = true;
  t_ = t;
  last_ = now;
  return aim;
}

}  // namespace follow::policies
