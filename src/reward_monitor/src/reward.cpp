#include "reward_monitor/reward.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace follow::reward {

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

RewardTerms compute_reward(const RewardParams& params, const Pose2& X_WR, const Pose2& X_WH) {
  // p_RH = R_WR^T (p_WH - p_WR)
  const double dx = X_WH.x - X_WR.x;
  const double dy = X_WH.y - X_WR.y;
  const double c = std::cos(X_WR.yaw);
  const double s = std::sin(X_WR.yaw);
  const double x_h = c * dx + s * dy;
  const double y_h = -s * dx + c * dy;

  RewardTerms t;
  t.distance = std::hypot(x_h, y_h);
  t.bearing = (x_h == 0.0 && y_h == 0.0) ? 0.0 : std::atan2(y_h, x_h);
  t.alpha = params.alpha == AlphaMode::kBearing ? t.bearing : wrap_angle(X_WH.yaw - X_WR.yaw);
  const double error = params.d - t.distance;
  t.constant_term = params.A;
  t.distance_term = -params.B * error * error;
  t.angle_term = -params.C * std::abs(t.alpha);
  t.reward = t.constant_term + t.distance_term + t.angle_term;
  return t;
}

}  // namespace follow::reward
