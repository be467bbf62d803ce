#pragma once
// The oracle follower on ground truth: the reference every learned policy is measured
// against, and the controller the classical baselines drive with.
#include <Eigen/Core>

#include "follow_episode/pose.hpp"

namespace follow::policies {

/// Turn toward the person when it is more than `turn_threshold` rad off the heading, else
/// walk when farther than `distance`, else turn toward it. An index into
/// episode::kPaperActions.
int oracle_action(const episode::Pose2& robot, const Eigen::Vector3d& person, double distance = 2.0,
                  double turn_threshold = 0.25);

}  // namespace follow::policies
