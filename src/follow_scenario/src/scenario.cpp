#include "follow_scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "follow_scenario/shapes.hpp"

namespace follow::scenario {
namespace fs = std::filesystem;

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    std::string at = file_;
    if (node.IsDefined() && node.Mark().line >= 0)
      at += ":" + std::to_string(node.Mark().line + 1) + ":" + std::to_string(node.Mark().column + 1);
    throw ScenarioError(at + ": " + key + ": " + what);
  }

  // Refuses keys nobody reads: a typo must not silently fall back to a default.
  void only(const YAML::Node& map, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!map.IsDefined()) return;
    if (!map.IsMap()) fail(map, key, "expected a mapping");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!ok.count(k)) {
        std::string list;
        for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (known: " + list + ")");
      }
    }
  }

  template <class T>
  T get(const YAML::Node& map, const std::string& key, const std::string& path, T fallback) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return fallback;
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, path, "cannot read '" + YAML::Dump(n) + "' as " + type_name<T>());
    }
  }

  double number(const YAML::Node& map, const std::string& key, const std::string& path, double fallback,
                double lo, double hi) const {
    const double v = get<double>(map, key, path, fallback);
    if (!(v >= lo && v <= hi) || !std::isfinite(v))
      fail(map[key], path, std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

  Range range(const YAML::Node& map, const std::string& key, const std::string& path, Range fallback, double lo,
              double hi) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return fallback;
    if (n.IsScalar()) {
      const double v = number(map, key, path, 0, lo, hi);
      return {v, v};
    }
    if (!n.IsSequence() || n.size() != 2) fail(n, path, "expected [low, high]");
    Range r{n[0].as<double>(), n[1].as<double>()};
    if (!(r.lo >= lo && r.hi <= hi && r.lo <= r.hi))
      fail(n, path, "[" + std::to_string(r.lo) + ", " + std::to_string(r.hi) + "] must lie in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "] with low <= high");
    return r;
  }

  Eigen::Vector2d point(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, path, "expected a point [x, y]");
    try {
      return {n[0].as<double>(), n[1].as<double>()};
    } catch (const YAML::Exception&) {
      fail(n, path, "expected numbers [x, y]");
    }
  }

 private:
  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, double>) return "a number";
    else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) return "an integer";
    else if constexpr (std::is_same_v<T, bool>) return "true or false";
    else return "a string";
  }
  std::string file_;
};

ActorScript read_trajectory(const Reader& r, const YAML::Node& t, const ActorScript& from_world, double speed) {
  r.only(t, "trajectory", {"shape", "points", "closed", "centre", "half_length", "yaw_deg", "waypoints", "loop",
                           "delay_start", "auto_start", "tension", "corner_cut"});
  ActorScript script;
  script.loop = r.get<bool>(t, "loop", "trajectory.loop", from_world.loop);
  script.delay_start = r.number(t, "delay_start", "trajectory.delay_start", from_world.delay_start, 0.0, 1e6);
  script.auto_start = r.get<bool>(t, "auto_start", "trajectory.auto_start", from_world.auto_start);
  const std::string shape = r.get<std::string>(t, "shape", "trajectory.shape", "");
  PathOptions o;
  o.speed = speed;
  o.corner_cut = r.number(t, "corner_cut", "trajectory.corner_cut", o.corner_cut, 0.0, 5.0);
  try {
    if (shape == "polygon") {
      const YAML::Node pts = t["points"];
      if (!pts.IsSequence() || pts.size() < 2) r.fail(pts.IsDefined() ? pts : t, "trajectory.points", "a polygon needs at least two [x, y] points");
      std::vector<Eigen::Vector2d> points;
      for (std::size_t i = 0; i < pts.size(); ++i) points.push_back(r.point(pts[i], "trajectory.points[" + std::to_string(i) + "]"));
      o.closed = r.get<bool>(t, "closed", "trajectory.closed", true);
      script.trajectories.push_back(polygon_trajectory(points, o));
    } else if (shape == "eight") {
      const Eigen::Vector2d c = t["centre"].IsDefined() ? r.point(t["centre"], "trajectory.centre") : Eigen::Vector2d::Zero();
      const double half = r.number(t, "half_length", "trajectory.half_length", 3.0, 0.1, 100.0);
      const double yaw = r.number(t, "yaw_deg", "trajectory.yaw_deg", 0.0, -360, 360) * M_PI / 180.0;
      script.trajectories.push_back(eight_trajectory(c, half, yaw, o));
    } else if (shape == "waypoints") {
      const YAML::Node wps = t["waypoints"];
      if (!wps.IsSequence() || wps.size() < 2) r.fail(wps.IsDefined() ? wps : t, "trajectory.waypoints", "needs at least two waypoints");
      Trajectory traj;
      traj.tension = r.number(t, "tension", "trajectory.tension", 0.0, 0.0, 1.0);
      for (std::size_t i = 0; i < wps.size(); ++i) {
        const std::string key = "trajectory.waypoints[" + std::to_string(i) + "]";
        r.only(wps[i], key, {"time", "pose"});
        const YAML::Node pose = wps[i]["pose"];
        if (!pose.IsSequence() || pose.size() != 6) r.fail(pose.IsDefined() ? pose : wps[i], key + ".pose", "expected [x, y, z, roll, pitch, yaw]");
        Waypoint w;
        w.time = r.number(wps[i], "time", key + ".time", -1.0, 0.0, 1e6);
        if (!traj.waypoints.empty() && !(w.time > traj.waypoints.back().time))
          r.fail(wps[i]["time"], key + ".time", "waypoint time " + std::to_string(w.time) + " does not increase");
        w.X_WA = Eigen::Isometry3d::Identity();
        w.X_WA.translation() = Eigen::Vector3d(pose[0].as<double>(), pose[1].as<double>(), pose[2].as<double>());
        w.X_WA.linear() = (Eigen::AngleAxisd(pose[5].as<double>(), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(pose[4].as<double>(), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(pose[3].as<double>(), Eigen::Vector3d::UnitX()))
                              .toRotationMatrix();
        traj.waypoints.push_back(w);
      }
      script.trajectories.push_back(traj);
    } else {
      r.fail(t["shape"].IsDefined() ? t["shape"] : t, "trajectory.shape",
             "'" + shape + "' is not polygon, eight or waypoints");
    }
  } catch (const std::invalid_argument& e) {
    r.fail(t, "trajectory", e.what());
  }
  return script;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  if (!fs::exists(path)) throw ScenarioError(path + ": scenario file does not exist");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": not valid YAML: " + e.msg);
  }
  const Reader r(path);
  if (!root.IsMap()) r.fail(root, "scenario", "expected a mapping of keys");
  r.only(root, "", {"name", "description", "world", "actor", "episodes", "seed", "control_period", "person",
                    "trajectory", "trajectories", "robot_start", "randomize", "reward", "termination"});
  Scenario s;
  s.file = path;
  s.name = r.get<std::string>(root, "name", "name", fs::path(path).stem().string());
  s.description = r.get<std::string>(root, "description", "description", "");
  const std::string world = r.get<std::string>(root, "world", "world", "");
  if (world.empty()) r.fail(root, "world", "missing: name the SDF world file");
  const fs::path world_path = fs::path(path).parent_path() / world;
  if (!fs::exists(world_path)) r.fail(root["world"], "world", "'" + world_path.string() + "' does not exist");
  s.world = load_world(world_path.string());
  validate_world(s.world);
  s.actor = r.get<std::string>(root, "actor", "actor", "");
  const Actor& actor = s.world.actor(s.actor);
  s.actor = actor.name;

  s.episodes = static_cast<int>(r.number(root, "episodes", "episodes", 50, 1, 1e7));
  s.seed = r.get<std::uint64_t>(root, "seed", "seed", 1);
  s.control_period = r.number(root, "control_period", "control_period", 0.5, 1e-3, 10.0);

  const YAML::Node person = root["person"];
  r.only(person, "person", {"speed", "stride_length"});
  s.person_speed = r.number(person, "speed", "person.speed", 0.55, 0.01, 5.0);
  s.stride_length = r.number(person, "stride_length", "person.stride_length", 1.3, 0.1, 5.0);

  const YAML::Node list = root["trajectories"];
  if (list.IsDefined()) {
    if (root["trajectory"].IsDefined()) r.fail(list, "trajectories", "give trajectory or trajectories, not both");
    if (!list.IsSequence() || list.size() == 0) r.fail(list, "trajectories", "expected a non-empty list of trajectories");
    for (std::size_t i = 0; i < list.size(); ++i)
      s.scripts.push_back(read_trajectory(r, list[i], actor.script, s.person_speed));
  } else {
    s.scripts.push_back(root["trajectory"].IsDefined()
                            ? read_trajectory(r, root["trajectory"], actor.script, s.person_speed)
                            : actor.script);
  }
  s.script = s.scripts.front();

  const YAML::Node start = root["robot_start"];
  r.only(start, "robot_start", {"behind", "lateral", "yaw_offset_deg"});
  s.robot_start.behind = r.number(start, "behind", "robot_start.behind", 2.0, -20, 20);
  s.robot_start.lateral = r.number(start, "lateral", "robot_start.lateral", 0.0, -20, 20);
  s.robot_start.yaw_offset = r.number(start, "yaw_offset_deg", "robot_start.yaw_offset_deg", 0.0, -360, 360) * M_PI / 180;

  const YAML::Node rnd = root["randomize"];
  r.only(rnd, "randomize", {"person_speed_scale", "start_phase", "light_intensity", "light_direction_deg",
                            "wall_colour_jitter", "floor_colour_jitter", "clothing_colours",
                            "obstacle_colours"});
  auto& z = s.randomize;
  z.person_speed_scale = r.range(rnd, "person_speed_scale", "randomize.person_speed_scale", z.person_speed_scale, 0.1, 5.0);
  z.start_phase = r.range(rnd, "start_phase", "randomize.start_phase", z.start_phase, 0.0, 1.0);
  z.light_intensity = r.range(rnd, "light_intensity", "randomize.light_intensity", z.light_intensity, 0.0, 5.0);
  z.light_direction_jitter = r.number(rnd, "light_direction_deg", "randomize.light_direction_deg", 0.0, 0, 90) * M_PI / 180;
  z.wall_colour_jitter = r.number(rnd, "wall_colour_jitter", "randomize.wall_colour_jitter", 0.0, 0, 1);
  z.floor_colour_jitter = r.number(rnd, "floor_colour_jitter", "randomize.floor_colour_jitter", 0.0, 0, 1);
  z.clothing_colours = r.get<bool>(rnd, "clothing_colours", "randomize.clothing_colours", false);
  z.obstacle_colours = r.get<bool>(rnd, "obstacle_colours", "randomize.obstacle_colours", false);

  const YAML::Node rw = root["reward"];
  r.only(rw, "reward", {"A", "B", "C", "d", "alpha"});
  s.reward.A = r.number(rw, "A", "reward.A", 10, -1e6, 1e6);
  s.reward.B = r.number(rw, "B", "reward.B", 5, -1e6, 1e6);
  s.reward.C = r.number(rw, "C", "reward.C", 10, -1e6, 1e6);
  s.reward.d = r.number(rw, "d", "reward.d", 2.0, 0.0, 100);
  s.reward.alpha = r.get<std::string>(rw, "alpha", "reward.alpha", "bearing");
  if (s.reward.alpha != "bearing" && s.reward.alpha != "heading")
    r.fail(rw["alpha"], "reward.alpha", "'" + s.reward.alpha + "' is not bearing or heading");

  const YAML::Node tm = root["termination"];
  r.only(tm, "termination", {"lost_distance", "lost_steps", "max_steps", "collisions"});
  s.termination.lost_distance = r.number(tm, "lost_distance", "termination.lost_distance", 5.0, 0.1, 100);
  s.termination.lost_steps = static_cast<int>(r.number(tm, "lost_steps", "termination.lost_steps", 10, 1, 1e6));
  s.termination.max_steps = static_cast<int>(r.number(tm, "max_steps", "termination.max_steps", 150, 1, 1e7));
  s.termination.collisions = r.get<bool>(tm, "collisions", "termination.collisions", true);
  return s;
}

std::vector<std::string> list_scenario_files(const std::string& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> scenario_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("FOLLOW_SCENARIO_PATH")) {
    std::stringstream s(env);
    std::string d;
    while (std::getline(s, d, ':'))
      if (!d.empty()) dirs.push_back(d);
  }
  dirs.push_back(FOLLOW_SCENARIOS_INSTALL);
  return dirs;
}

std::string resolve_scenario(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || fs::path(name_or_path).extension() == ".yaml") {
    if (fs::exists(name_or_path)) return name_or_path;
    throw ScenarioError(name_or_path + ": scenario file does not exist");
  }
  std::string searched;
  for (const auto& dir : scenario_search_path()) {
    const fs::path p = fs::path(dir) / (name_or_path + ".yaml");
    if (fs::exists(p)) return p.string();
    searched += (searched.empty() ? "" : ", ") + dir;
  }
  throw ScenarioError("unknown scenario '" + name_or_path + "' (searched " + searched +
                      "; list them with: follow_scenarios list)");
}

Eigen::Isometry3d robot_start_pose(const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WH,
                                   const RobotStart& start) {
  const Eigen::Vector3d path_dir = X_WB.linear().col(0);
  const Eigen::Vector2d left = Eigen::Vector2d(-path_dir.y(), path_dir.x()).normalized();
  const Eigen::Vector2d p = X_WB.translation().head<2>() + start.lateral * left;
  const Eigen::Vector2d to_person = X_WH.translation().head<2>() - p;
  const double yaw = std::atan2(to_person.y(), to_person.x()) + start.yaw_offset;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  X_WR.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  X_WR.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X_WR;
}

}  // namespace follow::scenario
