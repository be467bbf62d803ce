// The simulator's ground truth as the learner reads it: the auxiliary head's targets, and
// which of them put the person near the robot, aside of its heading or out of its camera's
// sight.
#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "a2c_agent/a2c.hpp"
#include "follow_episode/params.hpp"

namespace follow::a2c {
namespace {

// aux_target's positions: metres clipped to +-kClipMetres, then divided by kMetresPerUnit.
// --teacher-near-distance is bounded by kClipMetres in config.cpp (no torch there to read it).
constexpr double kClipMetres = 6.0;
constexpr double kMetresPerUnit = 4.0;

// The person's squared distance from the robot, m^2, from labels [M, kAuxTargets]; [M].
torch::Tensor squared_distance(const torch::Tensor& aux_targets) {
  return (aux_targets.slice(1, 0, 2) * kMetresPerUnit).pow(2).sum(-1);
}

// The person's bearing from the robot's heading, rad in (-pi, pi]; [M]. It needs no scale
// undone: both coordinates carry the same one.
torch::Tensor bearing(const torch::Tensor& aux_targets) {
  return torch::atan2(aux_targets.select(1, 1), aux_targets.select(1, 0));
}

}  // namespace

std::array<float, kAuxTargets> aux_target(double robot_x, double robot_y, double robot_yaw, double person_x,
                                          double person_y, double person_yaw) {
  const double dx = person_x - robot_x, dy = person_y - robot_y;
  const double c = std::cos(robot_yaw), s = std::sin(robot_yaw);
  auto scaled = [](double v) { return static_cast<float>(std::clamp(v, -kClipMetres, kClipMetres) / kMetresPerUnit); };
  const double heading = person_yaw - robot_yaw;
  return {scaled(c * dx + s * dy), scaled(-s * dx + c * dy), static_cast<float>(std::cos(heading)),
          static_cast<float>(std::sin(heading))};
}

torch::Tensor person_within(const torch::Tensor& aux_targets, double distance) {
  return (squared_distance(aux_targets) < distance * distance).to(torch::kFloat32);
}

torch::Tensor person_unseen(const torch::Tensor& aux_targets) {
  const episode::TerminationParams judge;
  const torch::Tensor outside = bearing(aux_targets).abs() > judge.camera_hfov / 2;
  const torch::Tensor far = squared_distance(aux_targets) > judge.lost_distance * judge.lost_distance;
  return torch::logical_or(outside, far).to(torch::kFloat32);
}

torch::Tensor person_aside(const torch::Tensor& aux_targets, double angle) {
  return (bearing(aux_targets).abs() > angle).to(torch::kFloat32);
}

}  // namespace follow::a2c
