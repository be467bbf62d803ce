#include "procedural_draw.hpp"

#include <algorithm>

#include "follow_episode/random.hpp"

namespace follow::scenario::detail {

using episode::uniform;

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

}  // namespace follow::scenario::detail
