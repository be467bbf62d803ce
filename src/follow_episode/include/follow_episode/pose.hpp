#pragma once
// A planar pose in the world frame: the robot's base, the person, what a policy is told.

namespace follow::episode {

/// Position (m) and yaw about +z (rad) in the world frame W.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

}  // namespace follow::episode
