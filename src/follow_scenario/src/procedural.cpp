#include "follow_scenario/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "follow_scenario/random.hpp"
#include "follow_scenario/shapes.hpp"
#include "yaml_reader.hpp"

namespace follow::scenario {
namespace fs = std::filesystem;

namespace {
using detail::Reader;
using Vec = Eigen::Vector2d;
using Polygon = std::vector<Vec>;

constexpr double kDeg = M_PI / 180.0;
constexpr double kWallThickness = 0.2;

// ---------------------------------------------------------------- geometry

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

double segment_distance(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

bool inside(const Polygon& poly, const Vec& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// Distance from p to the room's walls; negative outside the room.
double wall_clearance(const Polygon& room, const Vec& p) {
  double d = 1e9;
  for (std::size_t i = 0; i < room.size(); ++i) d = std::min(d, segment_distance(p, room[i], room[(i + 1) % room.size()]));
  return inside(room, p) ? d : -d;
}

double signed_area(const Polygon& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return a / 2;
}

bool segments_cross(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool simple_polygon(const Polygon& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a corner
      if (segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return false;
    }
  return true;
}

// ---------------------------------------------------------------- rooms

struct Room {
  std::string shape;
  Polygon outline;  // counter-clockwise, inner faces of the walls
  double width = 0, depth = 0;
};

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Room draw_room(const Family& f, const std::string& shape, std::mt19937_64& rng) {
  Room room;
  room.shape = shape;
  const double W = uniform(rng, f.room_size.lo, f.room_size.hi);
  const double H = std::max(f.room_size.lo, W * uniform(rng, 0.6, 1.0));
  Polygon p;
  if (room.shape == "rectangle") {
    p = rect(0, 0, W, H);
  } else if (room.shape == "l") {  // the north-east corner taken out
    const double cw = W * uniform(rng, 0.35, 0.55), ch = H * uniform(rng, 0.35, 0.55);
    p = {{0, 0}, {W, 0}, {W, H - ch}, {W - cw, H - ch}, {W - cw, H}, {0, H}};
  } else if (room.shape == "u") {  // a notch from the middle of the north wall
    const double Wu = std::max(W, 9.0);
    const double nw = Wu * uniform(rng, 0.2, 0.32), nd = H * uniform(rng, 0.35, 0.55);
    const double x0 = (Wu - nw) / 2, x1 = x0 + nw;
    p = {{0, 0}, {Wu, 0}, {Wu, H}, {x1, H}, {x1, H - nd}, {x0, H - nd}, {x0, H}, {0, H}};
  } else if (room.shape == "t") {  // a bar along the north wall, a stem down its middle
    const double bar = H * uniform(rng, 0.4, 0.55), stem = std::max(3.5, W * uniform(rng, 0.35, 0.5));
    const double x0 = (W - stem) / 2, x1 = x0 + stem;
    p = {{x0, 0}, {x1, 0}, {x1, H - bar}, {W, H - bar}, {W, H}, {0, H}, {0, H - bar}, {x0, H - bar}};
  } else {  // "rooms": two rooms joined by a corridor along x
    const double corridor = uniform(rng, 1.5, 3.0), cw = uniform(rng, 1.8, 2.4);
    const double wa = std::max(4.0, (W - corridor) * uniform(rng, 0.4, 0.6)), wb = std::max(4.0, W - corridor - wa);
    const double ha = std::max(4.5, H * uniform(rng, 0.7, 1.0)), hb = std::max(4.5, H * uniform(rng, 0.7, 1.0));
    // Both rooms and the corridor centred on one line: each one's south side.
    const double mid = std::max(ha, hb) / 2, ya = mid - ha / 2, yb = mid - hb / 2, yc = mid - cw / 2;
    const double x1 = wa, x2 = wa + corridor, x3 = wa + corridor + wb;
    p = {{0, ya},        {x1, ya},       {x1, yc},       {x2, yc},     {x2, yb},      {x3, yb},
         {x3, yb + hb}, {x2, yb + hb}, {x2, yc + cw}, {x1, yc + cw}, {x1, ya + ha}, {0, ya + ha}};
  }
  // Centre it on the origin and turn it by a drawn yaw.
  Vec lo = p.front(), hi = p.front();
  for (const auto& v : p) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec c = (lo + hi) / 2;
  const Eigen::Rotation2Dd R(uniform(rng, -M_PI, M_PI));
  for (auto& v : p) v = R * (v - c);
  if (signed_area(p) < 0) std::reverse(p.begin(), p.end());
  room.outline = p;
  room.width = hi.x() - lo.x();
  room.depth = hi.y() - lo.y();
  return room;
}

// ---------------------------------------------------------------- paths

struct Path {
  std::string kind;
  Trajectory trajectory;
  std::vector<Vec> dense;  // the ground track of one loop (every kind is closed), for the clearance checks
  int turns_left = 0, turns_right = 0;
  double max_turn_deg = 0;
  bool pause = false, speed_changes = false;
};

std::vector<Vec> track_of(const Trajectory& t) {
  std::vector<Vec> out;
  for (const auto& w : t.waypoints) out.push_back(w.X_WA.translation().head<2>());
  return out;
}

double track_length(const std::vector<Vec>& pts) {
  double s = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) s += (pts[i] - pts[i - 1]).norm();
  return s;
}

// The points of a track, resampled every `step` m.
std::vector<Vec> resample(const std::vector<Vec>& pts, double step) {
  std::vector<Vec> out;
  if (pts.empty()) return out;
  out.push_back(pts.front());
  double carry = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec d = pts[i] - pts[i - 1];
    const double len = d.norm();
    double s = step - carry;
    while (s <= len) {
      out.push_back(pts[i - 1] + d * (s / len));
      s += step;
    }
    carry = len - (s - step);
  }
  return out;
}

// The closed path fits the room: the person keeps `wall` m from the walls, and the cut a
// follower 2-3 m behind makes across a bend keeps the robot's footprint off them.
bool fits(const Room& room, const std::vector<Vec>& track, double wall) {
  const std::vector<Vec> pts = resample(track, 0.1);
  for (const auto& p : pts)
    if (wall_clearance(room.outline, p) < wall) return false;
  const int n = static_cast<int>(pts.size());
  for (int lag : {20, 30}) {
    for (int i = 0; i < n; ++i) {
      const Vec a = pts[static_cast<std::size_t>((i - lag + n) % n)], b = pts[static_cast<std::size_t>(i)];
      for (int k = 1; k < 10; ++k)
        if (wall_clearance(room.outline, a + (b - a) * (k / 10.0)) < 0.5) return false;
    }
  }
  return true;
}

// Turning angles at the corners of a closed polygon, rad, left positive.
std::vector<double> turns(const Polygon& p) {
  std::vector<double> out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec a = p[i] - p[(i + n - 1) % n], b = p[(i + 1) % n] - p[i];
    out.push_back(std::atan2(cross(a, b), a.dot(b)));
  }
  return out;
}

void count_turns(Path& path, const std::vector<double>& t) {
  for (double a : t) {
    (a > 0 ? path.turns_left : path.turns_right)++;
    path.max_turn_deg = std::max(path.max_turn_deg, std::abs(a) / kDeg);
  }
}

// A centre well inside the room.
Vec inner_point(const Room& room, std::mt19937_64& rng, double clearance) {
  const double r = std::max(room.width, room.depth) / 2;
  for (int k = 0; k < 200; ++k) {
    const Vec p(uniform(rng, -r, r), uniform(rng, -r, r));
    if (wall_clearance(room.outline, p) >= clearance) return p;
  }
  return Vec::Zero();
}

// A simple polygon of 3-7 corners around a drawn centre, every turn within the family's
// range; walked anticlockwise or clockwise.
bool draw_polygon(const Family& f, const Room& room, std::mt19937_64& rng, int min_corners, int max_corners,
                  Polygon& out) {
  const int n = min_corners + static_cast<int>(rng() % static_cast<std::uint64_t>(max_corners - min_corners + 1));
  // Corners inside the room (clear of its walls) within a drawn distance of a centre,
  // ordered by their angle about it: a star-shaped polygon, some corners reflex.
  const Vec c = inner_point(room, rng, 1.5);
  const double reach = uniform(rng, 2.5, std::max(3.0, std::max(room.width, room.depth) / 2));
  Polygon p;
  for (int k = 0; k < 60 && static_cast<int>(p.size()) < n; ++k) {
    const double a = uniform(rng, 0, 2 * M_PI), r = reach * std::sqrt(uniform(rng, 0.05, 1.0));
    const Vec q = c + r * Vec(std::cos(a), std::sin(a));
    if (wall_clearance(room.outline, q) >= f.wall_clearance + 0.2) p.push_back(q);
  }
  if (static_cast<int>(p.size()) < n) return false;
  std::sort(p.begin(), p.end(), [&](const Vec& x, const Vec& y) {
    return std::atan2(x.y() - c.y(), x.x() - c.x()) < std::atan2(y.y() - c.y(), y.x() - c.x());
  });
  if (rng() % 2) std::reverse(p.begin(), p.end());
  // Sides of 3 m or more and a loop of 14 m or more: on smaller loops a follower 2 m
  // behind ends up inside the loop, in the person's way.
  double perimeter = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double side = (p[(i + 1) % p.size()] - p[i]).norm();
    if (side < 3.0) return false;
    perimeter += side;
  }
  if (perimeter < 14.0) return false;
  for (double t : turns(p))
    if (std::abs(t) < f.turn_deg.lo * kDeg || std::abs(t) > f.turn_deg.hi * kDeg) return false;
  if (!simple_polygon(p)) return false;
  // After a sharp turn the person walks back past the follower, 2-3 m behind on the side
  // before: that side must keep 1 m clear of it (a follower cannot back away).
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec prev = p[(i + p.size() - 1) % p.size()], next = p[(i + 1) % p.size()];
    const Vec u = (p[i] - prev).normalized();
    for (double back : {2.0, 3.0})
      if (back < (p[i] - prev).norm() && segment_distance(p[i] - back * u, p[i], next) < 1.0) return false;
  }
  out = p;
  return true;
}

// Gazebo-style: the person walks each side in a straight line, then turns on the spot,
// a waypoint pair at every corner (Catmull-Rom, tension 0, overshoots them as Gazebo does).
Trajectory on_the_spot_script(const Polygon& p, double speed, double turn_rate) {
  Trajectory t;
  t.tension = 0.0;
  double time = 0;
  const std::size_t n = p.size();
  auto heading = [&](std::size_t i) {
    const Vec d = p[(i + 1) % n] - p[i];
    return std::atan2(d.y(), d.x());
  };
  double yaw = heading(0);
  t.waypoints.push_back(planar_waypoint(time, p[0], yaw));
  for (std::size_t i = 1; i <= n; ++i) {
    time += (p[i % n] - p[i - 1]).norm() / speed;
    t.waypoints.push_back(planar_waypoint(time, p[i % n], yaw));
    const double next = heading(i % n);
    const double turn = std::remainder(next - yaw, 2 * M_PI);
    time += std::max(0.5, std::abs(turn) / turn_rate);
    yaw += turn;  // unwrapped, so the spline turns the short way
    t.waypoints.push_back(planar_waypoint(time, p[i % n], yaw));
  }
  return t;
}

// Speed changes per stretch, and a pause, on a densely sampled walking trajectory.
void vary_timing(const Family& f, std::mt19937_64& rng, Path& path, double speed) {
  auto& w = path.trajectory.waypoints;
  const int stretches = 1 + static_cast<int>(rng() % 3);
  path.speed_changes = stretches > 1 && f.speed_change.hi > f.speed_change.lo;
  std::vector<double> factor;
  for (int k = 0; k < stretches; ++k) factor.push_back(path.speed_changes ? uniform(rng, f.speed_change.lo, f.speed_change.hi) : 1.0);
  const bool pause = uniform(rng, 0, 1) < f.pause_probability;
  const std::size_t pause_at = 1 + static_cast<std::size_t>(rng() % (w.size() - 2));
  const double pause_s = uniform(rng, f.pause_s.lo, f.pause_s.hi);
  std::vector<Waypoint> out{w.front()};
  for (std::size_t i = 1; i < w.size(); ++i) {
    const std::size_t stretch = std::min<std::size_t>(static_cast<std::size_t>(stretches) - 1,
                                                      i * static_cast<std::size_t>(stretches) / w.size());
    const double len = (w[i].X_WA.translation() - w[i - 1].X_WA.translation()).head<2>().norm();
    Waypoint next = w[i];
    next.time = out.back().time + len / (speed * factor[stretch]);
    out.push_back(next);
    if (pause && i == pause_at) {
      Waypoint held = next;
      held.time += pause_s;
      out.push_back(held);
      path.pause = true;
    }
  }
  w = out;
}

bool draw_path(const Family& f, const Room& room, const std::string& kind, std::mt19937_64& rng, Path& path) {
  path.kind = kind;  // named in the error when nothing fits
  const double speed = uniform(rng, f.person_speed.lo, f.person_speed.hi);
  PathOptions o;
  o.speed = speed;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    path = Path{};
    path.kind = kind;
    if (path.kind == "loop") {
      Polygon p;
      if (!draw_polygon(f, room, rng, 3, 7, p)) continue;
      path.trajectory = polygon_trajectory(p, o);
      count_turns(path, turns(p));
    } else if (path.kind == "gazebo_script") {
      Polygon p;
      if (!draw_polygon(f, room, rng, 3, 6, p)) continue;
      path.trajectory = on_the_spot_script(p, speed, uniform(rng, 1.0, 2.0));
      count_turns(path, turns(p));
    } else if (path.kind == "eight") {
      const Vec c = inner_point(room, rng, 2.0);
      const double half = uniform(rng, 2.5, std::max(2.6, std::max(room.width, room.depth) / 2 - 1.0));
      path.trajectory = eight_trajectory(c, half, uniform(rng, -M_PI, M_PI), o);
      path.turns_left = path.turns_right = 1;
    } else if (path.kind == "curve") {  // r(theta) = R (1 + a2 cos(2 theta + p2) + a3 cos(3 theta + p3))
      const Vec c = inner_point(room, rng, 2.0);
      const double R = uniform(rng, 1.8, std::max(1.9, std::max(room.width, room.depth) / 2 - 1.0));
      const double a2 = uniform(rng, 0, 0.3), a3 = uniform(rng, 0, 0.2);
      const double p2 = uniform(rng, 0, 2 * M_PI), p3 = uniform(rng, 0, 2 * M_PI);
      const double dir = rng() % 2 ? 1.0 : -1.0;
      std::vector<Vec> dense;
      for (int k = 0; k < 360; ++k) {
        const double th = dir * 2 * M_PI * k / 360;
        const double r = R * (1 + a2 * std::cos(2 * th + p2) + a3 * std::cos(3 * th + p3));
        dense.push_back(c + r * Vec(std::cos(th), std::sin(th)));
      }
      path.trajectory = path_trajectory(dense, o);  // o.closed: the curve closes on itself
      (dir > 0 ? path.turns_left : path.turns_right) = 1;
    } else {  // out_and_back: out along one line, round, and back toward the follower beside it
      const Vec a = inner_point(room, rng, 1.5);
      const double yaw = uniform(rng, -M_PI, M_PI), len = uniform(rng, 4.0, 10.0), side = uniform(rng, 1.1, 1.7);
      const Vec u(std::cos(yaw), std::sin(yaw));
      const Vec n = (rng() % 2 ? 1.0 : -1.0) * Vec(-u.y(), u.x());
      const Polygon p{a, a + len * u, a + len * u + side * n, a + side * n};
      PathOptions narrow = o;  // the turns at the ends are round, not cut square
      narrow.corner_cut = 0.45 * side;
      path.trajectory = polygon_trajectory(p, narrow);
      count_turns(path, turns(p));
    }
    path.dense = track_of(path.trajectory);
    if (!fits(room, path.dense, f.wall_clearance)) continue;
    if (path.kind != "gazebo_script") vary_timing(f, rng, path, speed);
    return true;
  }
  return false;
}

// ---------------------------------------------------------------- obstacles and looks

struct Obstacle {
  bool cylinder = false;
  Vec centre;
  double sx = 0, sy = 0, height = 0, yaw = 0;
  Colour colour;
  double radius() const { return cylinder ? sx / 2 : 0.5 * std::hypot(sx, sy); }
};

Colour drawn_colour(std::mt19937_64& rng, double brightness, double max_saturation) {
  // A hue and a saturation at the drawn brightness (HSV's value).
  const double h = uniform(rng, 0, 6), s = uniform(rng, 0, max_saturation), v = brightness;
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h) % 6) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  return {r + m, g + m, b + m, 1};
}

std::vector<Obstacle> place_obstacles(const Family& f, const Room& room, const Path& path, std::mt19937_64& rng) {
  const int wanted = static_cast<int>(std::lround(uniform(rng, f.obstacle_count.lo, f.obstacle_count.hi)));
  std::vector<Obstacle> out;
  const std::vector<Vec> track = resample(path.dense, 0.2);
  // The cut of a follower 2-3 m behind: chords between points 2 and 3 m apart on the track.
  std::vector<std::pair<Vec, Vec>> chords;
  for (std::size_t lag : {10u, 15u}) {
    for (std::size_t i = lag; i < track.size(); ++i) chords.emplace_back(track[i - lag], track[i]);
    if (track.size() > lag)
      for (std::size_t i = 0; i < lag; ++i) chords.emplace_back(track[track.size() - lag + i], track[i]);
  }
  for (int k = 0; k < wanted; ++k) {
    for (int attempt = 0; attempt < 300; ++attempt) {
      Obstacle o;
      o.cylinder = rng() % 2;
      o.sx = uniform(rng, f.obstacle_size.lo, f.obstacle_size.hi);
      o.sy = o.cylinder ? o.sx : uniform(rng, f.obstacle_size.lo, f.obstacle_size.hi);
      o.height = uniform(rng, 0.5, 2.0);
      o.yaw = o.cylinder ? 0.0 : uniform(rng, -M_PI, M_PI);
      const double r = std::max(room.width, room.depth) / 2;
      o.centre = Vec(uniform(rng, -r, r), uniform(rng, -r, r));
      o.colour = drawn_colour(rng, uniform(rng, 0.2, 0.9), 0.8);
      if (wall_clearance(room.outline, o.centre) < o.radius() + 0.1) continue;
      bool clear = true;
      for (const auto& p : track) clear = clear && (p - o.centre).norm() >= o.radius() + f.obstacle_path_clearance;
      for (const auto& [a, b] : chords) clear = clear && segment_distance(o.centre, a, b) >= o.radius() + 0.7;
      for (const auto& other : out) clear = clear && (other.centre - o.centre).norm() >= o.radius() + other.radius() + 0.3;
      if (!clear) continue;
      out.push_back(o);
      break;
    }
  }
  return out;
}

// ---------------------------------------------------------------- text

std::string num(double v, int precision = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", precision, v);
  std::string s = b;
  if (s.find_first_not_of("-0.") == std::string::npos) s = std::string(b + (b[0] == '-' ? 1 : 0));
  return s;
}

std::string rgba(const Colour& c) { return num(c.r) + " " + num(c.g) + " " + num(c.b) + " 1"; }
std::string rgb_list(const Colour& c) { return "[" + num(c.r) + ", " + num(c.g) + ", " + num(c.b) + "]"; }

void static_model(std::ostringstream& s, const std::string& name, const Vec& c, double z, double yaw,
                  const std::string& geometry, const Colour& colour) {
  s << "    <model name=\"" << name << "\">\n      <static>true</static>\n"
    << "      <pose>" << num(c.x()) << " " << num(c.y()) << " " << num(z) << " 0 0 " << num(yaw, 6) << "</pose>\n"
    << "      <link name=\"link\">\n"
    << "        <collision name=\"collision\"><geometry>" << geometry << "</geometry></collision>\n"
    << "        <visual name=\"visual\">\n          <geometry>" << geometry << "</geometry>\n"
    << "          <material><ambient>" << rgba(colour) << "</ambient><diffuse>" << rgba(colour)
    << "</diffuse></material>\n        </visual>\n      </link>\n    </model>\n";
}

}  // namespace

GeneratedScenario generate_scenario(const Family& f, const std::string& split_name, std::uint64_t seed, int draw) {
  const Split& split = split_for(f, split_name, seed);
  const auto episode = static_cast<std::uint32_t>(draw);
  // The room's shape and the path's kind are the seed's, whatever the draw: a kind that is
  // harder to fit is drawn again, not drawn less often.
  auto kind_rng = component_rng(seed, 0, f.name + ".kind");
  const std::string shape = f.room_shapes[kind_rng() % f.room_shapes.size()];
  const std::string kind = f.path_kinds[kind_rng() % f.path_kinds.size()];
  auto room_rng = component_rng(seed, episode, f.name + ".room");
  auto path_rng = component_rng(seed, episode, f.name + ".path");
  auto obstacle_rng = component_rng(seed, episode, f.name + ".obstacles");
  auto look_rng = component_rng(seed, episode, f.name + ".appearance");

  const Room room = draw_room(f, shape, room_rng);
  Path path;
  if (!draw_path(f, room, kind, path_rng, path))
    throw ScenarioError("family " + f.name + ": seed " + std::to_string(seed) + " draw " + std::to_string(draw) +
                        ": no " + path.kind + " path fits its " + room.shape + " room");
  const std::vector<Obstacle> obstacles = place_obstacles(f, room, path, obstacle_rng);

  const double wall_v = uniform(look_rng, f.wall_brightness.lo, f.wall_brightness.hi);
  const Colour wall_a = drawn_colour(look_rng, wall_v, 0.35);
  const Colour wall_b = drawn_colour(look_rng, std::clamp(wall_v * uniform(look_rng, 0.8, 1.1), 0.0, 1.0), 0.35);
  const Colour floor = drawn_colour(look_rng, uniform(look_rng, f.floor_brightness.lo, f.floor_brightness.hi), 0.3);
  const double light = uniform(look_rng, f.light_intensity.lo, f.light_intensity.hi);
  const double azimuth = uniform(look_rng, -M_PI, M_PI);
  const double elevation = uniform(look_rng, f.light_elevation_deg.lo, f.light_elevation_deg.hi) * kDeg;
  const Eigen::Vector3d to_ground(-std::cos(elevation) * std::cos(azimuth), -std::cos(elevation) * std::sin(azimuth),
                                  -std::sin(elevation));
  const double height = uniform(look_rng, f.person_height.lo, f.person_height.hi);
  const Colour shirt = drawn_colour(look_rng, uniform(look_rng, 0.15, 0.95), 0.9);
  const Colour trousers = drawn_colour(look_rng, uniform(look_rng, 0.1, 0.7), 0.7);

  GeneratedScenario g;
  g.name = f.name + "-" + std::to_string(seed);
  g.world_file = g.name + ".world";
  g.yaml_file = g.name + ".yaml";
  const int turns = path.turns_left + path.turns_right;
  auto bucket = [](double v, double lo, double hi, const char* a, const char* b, const char* c) {
    const double u = (v - lo) / std::max(1e-9, hi - lo);
    return std::string(u < 1.0 / 3 ? a : u < 2.0 / 3 ? b : c);
  };
  g.tags = {{"family", f.name},
            {"version", std::to_string(f.version)},
            {"split", split.name},
            {"seed", std::to_string(seed)},
            {"draw", std::to_string(draw)},
            {"room", room.shape},
            {"room_size", bucket(std::max(room.width, room.depth), 6, 16, "small", "medium", "large")},
            {"path", path.kind},
            {"turns", path.kind == "eight" || path.kind == "curve" ? "smooth"
                      : path.max_turn_deg >= 120                   ? "acute"
                      : path.max_turn_deg >= 60                    ? "right-angle"
                                                                   : "gentle"},
            {"timing", path.pause ? "pause" : path.speed_changes ? "speed-changes" : "steady"},
            {"obstacles", obstacles.empty() ? "none" : obstacles.size() <= 3 ? "1-3" : "4+"},
            {"light", bucket(light, f.light_intensity.lo, f.light_intensity.hi, "dim", "medium", "bright")},
            {"walls", bucket(wall_v, f.wall_brightness.lo, f.wall_brightness.hi, "dark", "medium", "light")},
            {"person_height", bucket(height, f.person_height.lo, f.person_height.hi, "short", "medium", "tall")}};

  // ------------------------------------------------ the SDF world
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n<!-- Generated: family " << f.name << " (version " << f.version << "), " << split.name
    << " split, seed " << seed << ", draw " << draw << ". A " << room.shape << " room "
    << num(room.width, 1) << " x " << num(room.depth, 1) << " m, " << obstacles.size() << " obstacle(s); the person walks a "
    << path.kind << " of " << num(track_length(path.dense), 1) << " m";
  if (turns > 0 && path.kind != "eight" && path.kind != "curve")
    s << " with " << path.turns_left << " left and " << path.turns_right << " right turn(s), the sharpest "
      << num(path.max_turn_deg, 0) << " degrees";
  s << ". Regenerate with: follow_scenarios generate " << f.name << " --split " << split.name << " --seed " << seed
    << " -->\n<sdf version=\"1.6\">\n  <world name=\"" << g.name << "\">\n";
  s << "    <light type=\"directional\" name=\"sun\">\n      <pose>0 0 10 0 0 0</pose>\n"
    << "      <diffuse>" << num(0.8 * light) << " " << num(0.8 * light) << " " << num(0.8 * light) << " 1</diffuse>\n"
    << "      <specular>0.2 0.2 0.2 1</specular>\n"
    << "      <direction>" << num(to_ground.x()) << " " << num(to_ground.y()) << " " << num(to_ground.z()) << "</direction>\n"
    << "    </light>\n";
  static_model(s, "floor", Vec::Zero(), 0.0, 0.0,
               "<plane><normal>0 0 1</normal><size>" + num(room.width + room.depth + 4, 1) + " " +
                   num(room.width + room.depth + 4, 1) + "</size></plane>",
               floor);
  const std::size_t n = room.outline.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec a = room.outline[i], b = room.outline[(i + 1) % n], d = b - a;
    const Vec out = Vec(d.y(), -d.x()).normalized();  // the outline runs anticlockwise
    const Vec c = (a + b) / 2 + out * (kWallThickness / 2);
    static_model(s, "wall_" + std::to_string(i), c, f.wall_height / 2, std::atan2(d.y(), d.x()),
                 "<box><size>" + num(d.norm() + kWallThickness) + " " + num(kWallThickness) + " " + num(f.wall_height) +
                     "</size></box>",
                 i % 2 ? wall_b : wall_a);
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string geometry = o.cylinder ? "<cylinder><radius>" + num(o.sx / 2) + "</radius><length>" + num(o.height) + "</length></cylinder>"
                                            : "<box><size>" + num(o.sx) + " " + num(o.sy) + " " + num(o.height) + "</size></box>";
    static_model(s, std::string(o.cylinder ? "obstacle_cylinder_" : "obstacle_box_") + std::to_string(i), o.centre,
                 o.height / 2, o.yaw, geometry, o.colour);
  }
  const auto& w0 = path.trajectory.waypoints.front();
  s << "    <actor name=\"person\">\n      <pose>" << num(w0.X_WA.translation().x()) << " " << num(w0.X_WA.translation().y())
    << " 0 0 0 0</pose>\n      <skin><filename>walk.dae</filename></skin>\n"
    << "      <animation name=\"walking\">\n        <filename>walk.dae</filename>\n        <interpolate_x>true</interpolate_x>\n"
    << "      </animation>\n      <script>\n        <loop>true</loop>\n        <delay_start>0</delay_start>\n"
    << "        <auto_start>true</auto_start>\n        <trajectory id=\"0\" type=\"walking\" tension=\""
    << num(path.trajectory.tension, 1) << "\">\n";
  double last_yaw = 0;
  for (std::size_t i = 0; i < path.trajectory.waypoints.size(); ++i) {
    const auto& w = path.trajectory.waypoints[i];
    const Eigen::Vector3d fwd = w.X_WA.linear().col(0);
    double yaw = std::atan2(fwd.y(), fwd.x());
    if (i > 0) yaw = last_yaw + std::remainder(yaw - last_yaw, 2 * M_PI);  // unwrapped: slerp turns the short way
    last_yaw = yaw;
    s << "          <waypoint><time>" << num(w.time) << "</time><pose>" << num(w.X_WA.translation().x()) << " "
      << num(w.X_WA.translation().y()) << " 0 0 0 " << num(yaw, 6) << "</pose></waypoint>\n";
  }
  s << "        </trajectory>\n      </script>\n    </actor>\n  </world>\n</sdf>\n";
  g.sdf = s.str();

  // ------------------------------------------------ the scenario YAML
  std::ostringstream y;
  y << "# Generated by: follow_scenarios generate " << f.name << " --split " << split.name << " --seed " << seed
    << "\n# (family file version " << f.version << "); edits are lost when it is generated again.\n"
    << "name: " << g.name << "\ndescription: >\n  Procedural world of family " << f.name << ", " << split.name
    << " split, seed " << seed << " (draw " << draw << "): a " << room.shape << " room, a " << path.kind
    << " path, " << obstacles.size() << " obstacle(s).\n"
    << "world: " << g.world_file << "\nepisodes: " << f.episodes << "\nseed: " << seed << "\ncontrol_period: 0.5\n"
    << "person: {speed: " << num(track_length(path.dense) / path.trajectory.duration())
    << ", stride_length: 1.3, height: " << num(height, 2) << ", shirt: " << rgb_list(shirt)
    << ", trousers: " << rgb_list(trousers) << "}\n"
    << "robot_start: {behind: 2.0}\nrandomize:\n  person_speed_scale: [0.9, 1.1]\n  start_phase: [0.0, 1.0]\ntags:\n";
  for (const auto& [k, v] : g.tags) y << "  " << k << ": \"" << v << "\"\n";
  g.yaml = y.str();
  return g;
}

}  // namespace follow::scenario
