#include "follow_scenario/shapes.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace follow::scenario {
namespace {

void check(const PathOptions& o) {
  if (!(o.speed > 0.0 && std::isfinite(o.speed)))
    throw std::invalid_argument("walking speed must be a positive number of m/s, got " + std::to_string(o.speed));
  if (!(o.spacing > 0.0)) throw std::invalid_argument("waypoint spacing must be > 0 m");
}

}  // namespace

Waypoint planar_waypoint(double t, const Eigen::Vector2d& p, double yaw) {
  Waypoint w;
  w.time = t;
  w.X_WA = Eigen::Isometry3d::Identity();
  w.X_WA.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  w.X_WA.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return w;
}

Trajectory path_trajectory(const std::vector<Eigen::Vector2d>& dense_in, const PathOptions& o) {
  check(o);
  std::vector<Eigen::Vector2d> dense = dense_in;
  if (o.closed && !dense.empty()) dense.push_back(dense.front());
  std::vector<double> s(dense.size(), 0.0);
  for (std::size_t i = 1; i < dense.size(); ++i) s[i] = s[i - 1] + (dense[i] - dense[i - 1]).norm();
  const double length = s.empty() ? 0.0 : s.back();
  if (dense.size() < 2 || !(length > 1e-6)) throw std::invalid_argument("the path has no length");
  const int n = std::max(2, static_cast<int>(std::round(length / o.spacing)));
  std::vector<Eigen::Vector2d> pts;
  std::size_t seg = 1;
  for (int k = 0; k <= n; ++k) {
    const double target = length * k / n;
    while (seg + 1 < s.size() && s[seg] < target) ++seg;
    const double span = s[seg] - s[seg - 1];
    const double u = span > 0 ? (target - s[seg - 1]) / span : 0.0;
    pts.push_back(dense[seg - 1] + u * (dense[seg] - dense[seg - 1]));
  }
  Trajectory traj;
  traj.type = "walking";
  traj.tension = 0.0;
  for (int k = 0; k <= n; ++k) {
    // Heading along the path: central differences (wrapping on a closed path).
    Eigen::Vector2d ahead, back;
    if (o.closed) {
      ahead = pts[k == n ? 1 : k + 1];
      back = pts[k == 0 ? n - 1 : k - 1];
    } else {
      ahead = pts[std::min(k + 1, n)];
      back = pts[std::max(k - 1, 0)];
    }
    const Eigen::Vector2d d = ahead - back;
    traj.waypoints.push_back(planar_waypoint(o.start_time + (length * k / n) / o.speed, pts[k], std::atan2(d.y(), d.x())));
  }
  return traj;
}

Trajectory polygon_trajectory(const std::vector<Eigen::Vector2d>& points, const PathOptions& o) {
  check(o);
  if (points.size() < 2) throw std::invalid_argument("a polygon needs at least 2 points");
  const std::size_t n = points.size();
  std::vector<Eigen::Vector2d> dense;
  // Each corner becomes a quadratic Bezier from cut-before to cut-after, control point at
  // the corner; the cut never takes more than 45% of either side.
  auto corner = [&](std::size_t i) {
    const Eigen::Vector2d prev = points[(i + n - 1) % n], p = points[i], next = points[(i + 1) % n];
    const double cut = std::min({o.corner_cut, 0.45 * (p - prev).norm(), 0.45 * (next - p).norm()});
    const Eigen::Vector2d a = p + cut * (prev - p).normalized();
    const Eigen::Vector2d b = p + cut * (next - p).normalized();
    const int steps = 12;
    for (int k = 0; k <= steps; ++k) {
      const double u = static_cast<double>(k) / steps;
      dense.push_back((1 - u) * (1 - u) * a + 2 * (1 - u) * u * p + u * u * b);
    }
  };
  if (o.closed) {
    // Begin where point 0's rounded corner ends, heading from point 0 to point 1; that
    // corner closes the loop.
    for (std::size_t i = 1; i < n; ++i) corner(i);
    corner(0);
    const Eigen::Vector2d start = dense.back();
    dense.insert(dense.begin(), start);
    dense.pop_back();
  } else {
    dense.push_back(points.front());
    for (std::size_t i = 1; i + 1 < n; ++i) corner(i);
    dense.push_back(points.back());
  }
  return path_trajectory(dense, o);
}

Trajectory eight_trajectory(const Eigen::Vector2d& centre, double half_length, double yaw, const PathOptions& o) {
  check(o);
  if (!(half_length > 0.0)) throw std::invalid_argument("an eight needs a half length > 0 m");
  std::vector<Eigen::Vector2d> dense;
  const int samples = 720;
  const Eigen::Rotation2Dd R(yaw);
  // Lemniscate of Bernoulli, starting at the crossing heading along +x (t = -pi/2 .. 3pi/2).
  for (int k = 0; k < samples; ++k) {
    const double t = -M_PI / 2 + 2 * M_PI * k / samples;
    const double den = 1.0 + std::sin(t) * std::sin(t);
    const Eigen::Vector2d p(half_length * std::cos(t) / den, half_length * std::sin(t) * std::cos(t) / den);
    dense.push_back(centre + R * p);
  }
  PathOptions closed = o;
  closed.closed = true;
  return path_trajectory(dense, closed);
}

}  // namespace follow::scenario
