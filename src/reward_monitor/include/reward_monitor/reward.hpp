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

namespace follow::reward {

/// A planar pose in the world frame W: position (m) and yaw about +z (rad).
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

enum class AlphaMode { kBearing, kHeadingDifference };

/// Parses "bearing" or "heading"; throws std::invalid_argument naming the text.
AlphaMode parse_alpha_mode(std::string_view text);
const char* to_string(AlphaMode mode);

/// Table 3 of the paper.
struct RewardParams {
  double A = 10.0;             ///< reward at the ideal distance, straight ahead
  double B = 5.0;              ///< weight of the squared distance error, 1/m^2
  double C = 10.0;             ///< weight of |alpha|, 1/rad
  double d = 2.0;              ///< ideal following distance, m
  AlphaMode alpha = AlphaMode::kBearing;
};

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
