#pragma once
// Conversions between the ROS message types and the plain values cores work with.
#include <cstdint>

#include "builtin_interfaces/msg/Time.h"
#include "follow_episode/pose.hpp"
#include "geometry_msgs/msg/Pose.h"
#include "geometry_msgs/msg/Quaternion.h"

namespace follow::node {

/// Simulation time in nanoseconds from a ROS Time.
std::int64_t to_ns(const builtin_interfaces::msg::Time& t);
/// A ROS Time from nanoseconds (>= 0).
builtin_interfaces::msg::Time to_time(std::int64_t ns);

/// Yaw (rotation about +z, rad) of a unit quaternion.
double yaw_of(const geometry_msgs::msg::Quaternion& q);
/// The quaternion of a pure rotation about +z by `yaw` rad.
geometry_msgs::msg::Quaternion from_yaw(double yaw);

/// The planar part of a pose: x, y and the yaw.
episode::Pose2 pose2_of(const geometry_msgs::msg::Pose& pose);

/// True when every number of the pose is finite and the quaternion has unit norm (1e-3).
bool is_valid(const geometry_msgs::msg::Pose& pose);

}  // namespace follow::node
