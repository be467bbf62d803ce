#pragma once
// The shapes a procedural family draws: the room outline and the person's path in it, with
// the geometry both need. Internal to follow_scenario (procedural.cpp writes the world).
#include <Eigen/Core>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "follow_scenario/procedural.hpp"
#include "follow_scenario/shapes.hpp"

namespace follow::scenario::detail {

using Vec = Eigen::Vector2d;
using Polygon = std::vector<Vec>;

constexpr double kDeg = M_PI / 180.0;
constexpr double kWallThickness = 0.2;

struct Room {
  std::string shape;
  Polygon outline;  // counter-clockwise, inner faces of the walls
  double width = 0, depth = 0;
};

struct Path {
  std::string kind;
  Trajectory trajectory;
  std::vector<Vec> dense;  // the ground track of one loop (every kind is closed), for the clearance checks
  int turns_left = 0, turns_right = 0;
  double max_turn_deg = 0;
  bool pause = false, speed_changes = false;
};

double segment_distance(const Vec& p, const Vec& a, const Vec& b);
/// Distance from p to the room's walls; negative outside the room.
double wall_clearance(const Polygon& room, const Vec& p);
double track_length(const std::vector<Vec>& pts);
/// The points of a track, resampled every `step` m.
std::vector<Vec> resample(const std::vector<Vec>& pts, double step);
/// The closed path fits the room: the person keeps `wall` m from the walls, and the cut a
/// follower 2-3 m behind makes across a bend keeps the robot's footprint off them.
bool fits(const Room& room, const std::vector<Vec>& track, double wall);
/// Turning angles at the corners of a closed polygon, rad, left positive.
std::vector<double> turns(const Polygon& p);

/// A room of `shape` (rectangle, l, u, t, rooms), turned by a drawn yaw.
Room draw_room(const Family& f, const std::string& shape, std::mt19937_64& rng);
/// A path of `kind` in the room; false when the draw does not fit (draw again).
bool draw_path(const Family& f, const Room& room, const std::string& kind, std::mt19937_64& rng, Path& path);

}  // namespace follow::scenario::detail
