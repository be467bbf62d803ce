#include "follow_scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "follow_scenario/shapes.hpp"
#include "yaml_reader.hpp"

namespace follow::scenario {
namespace fs = std::filesystem;

namespace {
using detail::Reader;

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

Tags read_tags(const Reader& r, const YAML::Node& root) {
  Tags tags;
  const YAML::Node t = root["tags"];
  if (!t.IsDefined()) return tags;
  if (!t.IsMap()) r.fail(t, "tags", "expected a mapping of labels");
  for (const auto& kv : t) {
    if (!kv.second.IsScalar()) r.fail(kv.second, "tags." + kv.first.as<std::string>(), "expected a single value");
    tags.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
  }
  return tags;
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  YAML::Node root = detail::load_yaml(path, "scenario file");
  const Reader r(path);
  if (!root.IsMap()) r.fail(root, "scenario", "expected a mapping of keys");
  r.only(root, "", {"name", "description", "world", "actor", "episodes", "seed", "control_period", "person",
                    "trajectory", "trajectories", "robot_start", "randomize", "reward", "termination",
                    "derived_from", "tags"});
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
  r.only(person, "person", {"speed", "stride_length", "height", "shirt", "trousers"});
  s.person_speed = r.number(person, "speed", "person.speed", 0.55, 0.01, 5.0);
  s.stride_length = r.number(person, "stride_length", "person.stride_length", 1.3, 0.1, 5.0);
  s.person_height = r.number(person, "height", "person.height", 1.72, 1.0, 2.2);
  if (person.IsDefined()) {
    if (person["shirt"].IsDefined()) s.shirt = r.colour(person["shirt"], "person.shirt");
    if (person["trousers"].IsDefined()) s.trousers = r.colour(person["trousers"], "person.trousers");
  }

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
                            "obstacle_colours", "robot_speed_scale", "control_period"});
  auto& z = s.randomize;
  z.person_speed_scale = r.range(rnd, "person_speed_scale", "randomize.person_speed_scale", z.person_speed_scale, 0.1, 5.0);
  z.start_phase = r.range(rnd, "start_phase", "randomize.start_phase", z.start_phase, 0.0, 1.0);
  z.light_intensity = r.range(rnd, "light_intensity", "randomize.light_intensity", z.light_intensity, 0.0, 5.0);
  z.light_direction_jitter = r.number(rnd, "light_direction_deg", "randomize.light_direction_deg", 0.0, 0, 90) * M_PI / 180;
  z.wall_colour_jitter = r.number(rnd, "wall_colour_jitter", "randomize.wall_colour_jitter", 0.0, 0, 1);
  z.floor_colour_jitter = r.number(rnd, "floor_colour_jitter", "randomize.floor_colour_jitter", 0.0, 0, 1);
  z.clothing_colours = r.get<bool>(rnd, "clothing_colours", "randomize.clothing_colours", false);
  z.obstacle_colours = r.get<bool>(rnd, "obstacle_colours", "randomize.obstacle_colours", false);
  z.robot_speed_scale = r.range(rnd, "robot_speed_scale", "randomize.robot_speed_scale", z.robot_speed_scale, 0.1, 3.0);
  if (rnd.IsDefined() && rnd["control_period"].IsDefined())
    z.control_period = r.range(rnd, "control_period", "randomize.control_period", {s.control_period, s.control_period},
                               1e-3, 10.0);

  const YAML::Node rw = root["reward"];
  r.only(rw, "reward", {"A", "B", "C", "d", "alpha"});
  s.reward.A = r.number(rw, "A", "reward.A", 10, -1e6, 1e6);
  s.reward.B = r.number(rw, "B", "reward.B", 5, -1e6, 1e6);
  s.reward.C = r.number(rw, "C", "reward.C", 10, -1e6, 1e6);
  s.reward.d = r.number(rw, "d", "reward.d", 2.0, 0.0, 100);
  const std::string alpha = r.get<std::string>(rw, "alpha", "reward.alpha", "bearing");
  if (alpha != "bearing" && alpha != "heading")
    r.fail(rw["alpha"], "reward.alpha", "'" + alpha + "' is not bearing or heading");
  s.reward.alpha = episode::parse_alpha_mode(alpha);

  const YAML::Node tm = root["termination"];
  r.only(tm, "termination", {"lost_distance", "lost_steps", "max_steps", "collisions"});
  s.termination.lost_distance = r.number(tm, "lost_distance", "termination.lost_distance", 5.0, 0.1, 100);
  s.termination.lost_steps_limit = static_cast<int>(r.number(tm, "lost_steps", "termination.lost_steps", 10, 1, 1e6));
  s.termination.max_steps = static_cast<int>(r.number(tm, "max_steps", "termination.max_steps", 150, 1, 1e7));
  s.termination.fail_on_collision = r.get<bool>(tm, "collisions", "termination.collisions", true);

  if (const YAML::Node d = root["derived_from"]; d.IsDefined()) {
    if (!d.IsSequence()) r.fail(d, "derived_from", "expected a list of test scenario names");
    for (std::size_t i = 0; i < d.size(); ++i)
      s.derived_from.push_back(r.get<std::string>(d, i, "derived_from[" + std::to_string(i) + "]"));
  }
  s.tags = read_tags(r, root);
  return s;
}

std::string Scenario::derived_from_text() const {
  std::string text;
  for (const auto& t : derived_from) text += (text.empty() ? "" : ", ") + t;
  return text;
}

std::string find_tag(const Tags& tags, const std::string& key) {
  for (const auto& [k, v] : tags)
    if (k == key) return v;
  return {};
}

Tags load_scenario_tags(const std::string& path) {
  YAML::Node root = detail::load_yaml(path, "scenario file");
  const Reader r(path);
  if (!root.IsMap()) r.fail(root, "scenario", "expected a mapping of keys");
  return read_tags(r, root);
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

std::string scenario_variant_yaml(const std::string& file, const ScenarioVariant& v) {
  (void)load_scenario(file);  // the original is valid
  YAML::Node root = detail::load_yaml(file, "scenario file");
  root["name"] = v.name;
  root["world"] = fs::absolute(fs::path(file).parent_path() / root["world"].as<std::string>()).lexically_normal().string();
  if (v.seed) root["seed"] = *v.seed;
  auto range = [](const Range& r) {
    YAML::Node n(YAML::NodeType::Sequence);
    n.SetStyle(YAML::EmitterStyle::Flow);
    n.push_back(r.lo);
    n.push_back(r.hi);
    return n;
  };
  if (v.robot_speed_scale) root["randomize"]["robot_speed_scale"] = range(*v.robot_speed_scale);
  if (v.control_period) root["randomize"]["control_period"] = range(*v.control_period);
  if (!v.note.empty())
    root["description"] = (root["description"].IsDefined() ? root["description"].as<std::string>() : std::string()) +
                          " Variant: " + v.note;
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << root;
  return "# A variant of " + fs::absolute(file).lexically_normal().string() + "\n" + std::string(out.c_str()) + "\n";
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
