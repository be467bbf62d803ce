#pragma once
// Eq. 1 of the paper, from ground-truth planar poses at one simulation time.
//
//   r = A - B * (d - |p_RH|)^2 - C * |alpha|
//
// p_RH = (x_h, y_h) is the person's (H) position in the robot's (R) base frame, metres.
// alpha, radians, is by default the bearing of the person in the robot frame,
// atan2(y_h, x_h) (highest reward with the person straight ahead); kHeadingDifference
// takes the paper's literal wording, the angle between the person's and robot's x-axes.
#include <string_view>

#include "follow_episode/params.hpp"
#include "follow_episode/pose.hpp"

namespace follow::reward {

using episode::Pose2;

using episode::AlphaMode;
using episode::parse_alpha_mode;
using episode::RewardParams;
using episode::to_string;

/// One step's reward with its terms and the geometry it came from.
struct RewardTerms {
  double reward = 0.0;
  double constant_term = 0.0;  ///< A
  double distance_term = 0.0;  ///< -B * (d - distance)^2
  double angle_term = 0.0;     ///< -C * |alpha|
  double distance = 0.0;       ///< |p_RH|, m
  double bearing = 0.0;        ///< atan2(y_h, x_h), rad, in (-pi, pi]
  double alpha = 0.0;          ///< the angle the reward used, rad, in (-pi, pi]
};

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

/// Eq. 1 for robot pose X_WR and person pose X_WH, both in the world frame.
RewardTerms compute_reward(const RewardParams& params, const Pose2& X_WR, const Pose2& X_WH);

}  // namespace follow::reward
