#include "follow_policies/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace follow::policies {

ClearanceMap::ClearanceMap(const scenario::World& world) {
  for (const auto& s : world.solids) {
    if (s.role == scenario::SolidRole::kFloor || s.shape == scenario::SolidShape::kPlane) continue;
    const Eigen::Vector3d z = s.X_WS.linear().col(2);
    if (std::abs(z.z()) < 0.99) continue;  // not upright: not a footprint in the plane
    const Eigen::Vector2d c = s.X_WS.translation().head<2>();
    if (s.shape == scenario::SolidShape::kCylinder) {
      circles_.push_back({c, 0.5 * s.size.x()});
    } else {
      const Eigen::Vector3d x = s.X_WS.linear().col(0);
      const double yaw = std::atan2(x.y(), x.x());
      boxes_.push_back({c, 0.5 * s.size.head<2>(), std::cos(yaw), std::sin(yaw)});
    }
  }
}

double ClearanceMap::clearance(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::max();
  for (const auto& b : boxes_) {
    const Eigen::Vector2d d = p - b.centre;
    const Eigen::Vector2d local(b.cos_yaw * d.x() + b.sin_yaw * d.y(), -b.sin_yaw * d.x() + b.cos_yaw * d.y());
    const Eigen::Vector2d out = (local.cwiseAbs() - b.half).cwiseMax(0.0);
    best = std::min(best, out.norm());
  }
  for (const auto& c : circles_) best = std::min(best, std::max(0.0, (p - c.centre).norm() - c.radius));
  return best;
}

std::vector<ClearanceMap> load_clearance_maps(const std::vector<std::string>& worlds, std::size_t envs,
                                              const std::string& flag) {
  if (worlds.size() != 1 && worlds.size() != envs)
    throw std::runtime_error(flag + ": " + std::to_string(worlds.size()) + " files for " + std::to_string(envs) +
                             " environments (give one, or one per namespace)");
  std::map<std::string, std::size_t> first;  // file -> the map read from it
  std::vector<ClearanceMap> maps;
  for (std::size_t k = 0; k < envs; ++k) {
    const std::string& file = worlds[worlds.size() == 1 ? 0 : k];
    const auto it = first.find(file);
    if (it != first.end()) {
      maps.push_back(maps[it->second]);
    } else {
      first.emplace(file, maps.size());
      maps.emplace_back(scenario::load_world(file));
    }
  }
  return maps;
}

namespace {

// Whether walking straight on from (x, y, yaw) keeps the clearance, or at least does not
// bring the robot closer than it is.
bool way_clear(const ClearanceMap& map, double x, double y, double yaw, const SafeTeacherOptions& o) {
  const double now = map.clearance({x, y});
  const int n = std::max(1, static_cast<int>(std::ceil(o.lookahead / 0.1)));
  for (int i = 1; i <= n; ++i) {
    const double s = o.lookahead * i / n;
    const double c = map.clearance({x + s * std::cos(yaw), y + s * std::sin(yaw)});
    if (c < o.clearance && c < now - 1e-6) return false;
  }
  return true;
}

}  // namespace

int safe_oracle_action(const episode::Pose2& robot, const Eigen::Vector3d& person, const ClearanceMap& map,
                       const SafeTeacherOptions& o) {
  const int wanted = oracle_action(robot, person, o.follow_distance, o.turn_threshold);
  const double dx = person.x() - robot.x, dy = person.y() - robot.y;
  const double bearing = bearing_to(robot, person);
  if (wanted != 0) {
    // Turning toward a person farther than the following distance, with the way toward
    // them blocked and the way ahead clear (and not away from them): walk on past the
    // obstacle instead of turning back into it.
    const bool far = std::hypot(dx, dy) > o.follow_distance;
    if (far && std::abs(bearing) < M_PI / 2 && !way_clear(map, robot.x, robot.y, robot.yaw + bearing, o) &&
        way_clear(map, robot.x, robot.y, robot.yaw, o))
      return 0;
    return wanted;
  }
  if (way_clear(map, robot.x, robot.y, robot.yaw, o)) return 0;
  // Turn steps until the way ahead is clear, each way round (at most half a turn).
  const int most = static_cast<int>(std::ceil(M_PI / o.turn_step));
  auto steps_to_clear = [&](double sign) {
    for (int k = 1; k <= most; ++k)
      if (way_clear(map, robot.x, robot.y, robot.yaw + sign * k * o.turn_step, o)) return k;
    return most + 1;
  };
  const int left = steps_to_clear(1.0), right = steps_to_clear(-1.0);
  if (left != right) return left < right ? 1 : 2;
  return bearing >= 0 ? 1 : 2;
}

}  // namespace follow::policies
