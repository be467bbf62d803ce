#pragma once
// Trajectories written as shapes: a polygon or a figure eight plus a walking speed, from
// which waypoint times are derived. Corners are rounded (a person does not stop and spin
// at a corner) and the path is resampled at even spacing, so the actor's Catmull-Rom
// interpolation walks it at a constant speed.
#include <Eigen/Core>
#include <vector>

#include "follow_scenario/world.hpp"

namespace follow::scenario {

struct PathOptions {
  double speed = 0.55;          ///< m/s along the path
  double spacing = 0.25;        ///< m between waypoints
  double corner_cut = 0.35;     ///< m of each side a corner's curve starts before it
  bool closed = true;           ///< the last point joins the first
  double start_time = 0.0;
};

/// A waypoint at time `t` at `p` on the floor, facing `yaw` (rad about +z).
Waypoint planar_waypoint(double t, const Eigen::Vector2d& p, double yaw);

/// Waypoints along polygon `points` (x, y in the world frame), with rounded corners.
/// Throws std::invalid_argument for fewer than 2 points or a non-positive speed.
Trajectory polygon_trajectory(const std::vector<Eigen::Vector2d>& points, const PathOptions& options);

/// Waypoints along a lemniscate of Bernoulli centred at `centre`, `half_length` from the
/// centre to each tip along its long axis, which makes `yaw` with the world's x.
Trajectory eight_trajectory(const Eigen::Vector2d& centre, double half_length, double yaw,
                            const PathOptions& options);

/// Resamples a dense polyline at even arc length into waypoints timed by speed, with
/// yaw along the path.
Trajectory path_trajectory(const std::vector<Eigen::Vector2d>& dense, const PathOptions& options);

}  // namespace follow::scenario
