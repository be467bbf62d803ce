#include "follow_scenario/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "follow_episode/random.hpp"
#include "follow_scenario/shapes.hpp"
#include "procedural_draw.hpp"
#include "yaml_reader.hpp"

namespace follow::scenario {

using episode::component_rng;
using episode::uniform;
namespace fs = std::filesystem;

namespace {
using detail::Path;
using detail::Polygon;
using detail::Reader;
using detail::Room;
using detail::Vec;
using detail::kDeg;
using detail::kWallThickness;
using detail::draw_path;
using detail::draw_room;
using detail::fits;
using detail::resample;
using detail::segment_distance;
using detail::track_length;
using detail::turns;
using detail::wall_clearance;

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
