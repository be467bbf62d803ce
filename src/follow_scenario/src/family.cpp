// Family files: loading, lookup on the scenario path, and their splits.
#include <algorithm>
#include <filesystem>

#include "follow_scenario/procedural.hpp"
#include "yaml_reader.hpp"

namespace follow::scenario {
namespace fs = std::filesystem;

namespace {
using detail::Reader;

std::vector<std::string> read_names(const Reader& r, const YAML::Node& map, const std::string& key,
                                    const std::string& path, std::vector<std::string> fallback,
                                    const std::vector<std::string>& known) {
  const YAML::Node n = map[key];
  if (!n.IsDefined()) return fallback;
  if (!n.IsSequence() || n.size() == 0) r.fail(n, path, "expected a non-empty list");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string v = r.get<std::string>(n, i, path);
    if (std::find(known.begin(), known.end(), v) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      r.fail(n[i], path, "'" + v + "' is not one of " + list);
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace

Family load_family(const std::string& path) {
  YAML::Node root = detail::load_yaml(path, "family file");
  const Reader r(path);
  if (!root.IsMap()) r.fail(root, "family", "expected a mapping of keys");
  r.only(root, "", {"family", "version", "description", "splits", "room", "obstacles", "path", "appearance", "episodes",
                    "feasibility"});
  Family f;
  f.file = path;
  f.name = r.get<std::string>(root, "family", "family", "");
  if (f.name.empty()) r.fail(root, "family", "missing: name the family (e.g. rooms-v1)");
  if (f.name.find_first_of("/ \t") != std::string::npos) r.fail(root["family"], "family", "'" + f.name + "' must not hold '/' or spaces");
  f.version = static_cast<int>(r.number(root, "version", "version", 1, 1, 1e6));
  f.description = r.get<std::string>(root, "description", "description", "");

  const YAML::Node sp = root["splits"];
  if (!sp.IsDefined() || !sp.IsMap() || sp.size() == 0) r.fail(sp.IsDefined() ? sp : root, "splits", "expected a mapping of split: [first, last] seeds");
  for (const auto& kv : sp) {
    const std::string name = kv.first.as<std::string>(), key = "splits." + name;
    if (!kv.second.IsSequence() || kv.second.size() != 2) r.fail(kv.second, key, "expected [first, last] seeds");
    Split s{name, r.get<std::uint64_t>(kv.second, 0, key), r.get<std::uint64_t>(kv.second, 1, key)};
    if (s.last < s.first) r.fail(kv.second, key, "the last seed " + std::to_string(s.last) + " is below the first " + std::to_string(s.first));
    for (const auto& other : f.splits)
      if (s.first <= other.last && other.first <= s.last)
        r.fail(kv.second, key, "overlaps split " + other.name + " [" + std::to_string(other.first) + ", " + std::to_string(other.last) + "]");
    f.splits.push_back(s);
  }

  const YAML::Node room = root["room"];
  r.only(room, "room", {"shapes", "size", "wall_height", "wall_brightness", "floor_brightness"});
  f.room_shapes = read_names(r, room, "shapes", "room.shapes", f.room_shapes, {"rectangle", "l", "u", "t", "rooms"});
  f.room_size = r.range(room, "size", "room.size", f.room_size, 6.0, 40.0);
  f.wall_height = r.number(room, "wall_height", "room.wall_height", f.wall_height, 1.0, 10.0);
  f.wall_brightness = r.range(room, "wall_brightness", "room.wall_brightness", f.wall_brightness, 0.0, 1.0);
  f.floor_brightness = r.range(room, "floor_brightness", "room.floor_brightness", f.floor_brightness, 0.0, 1.0);

  const YAML::Node ob = root["obstacles"];
  r.only(ob, "obstacles", {"count", "size", "path_clearance"});
  f.obstacle_count = r.range(ob, "count", "obstacles.count", f.obstacle_count, 0, 30);
  f.obstacle_size = r.range(ob, "size", "obstacles.size", f.obstacle_size, 0.1, 3.0);
  f.obstacle_path_clearance = r.number(ob, "path_clearance", "obstacles.path_clearance", f.obstacle_path_clearance, 0.3, 5.0);

  const YAML::Node pa = root["path"];
  r.only(pa, "path", {"kinds", "turn_deg", "speed", "pause_probability", "pause_s", "speed_change", "wall_clearance"});
  f.path_kinds = read_names(r, pa, "kinds", "path.kinds", f.path_kinds, {"loop", "eight", "curve", "out_and_back", "gazebo_script"});
  f.turn_deg = r.range(pa, "turn_deg", "path.turn_deg", f.turn_deg, 5.0, 175.0);
  f.person_speed = r.range(pa, "speed", "path.speed", f.person_speed, 0.1, 2.0);
  f.pause_probability = r.number(pa, "pause_probability", "path.pause_probability", f.pause_probability, 0.0, 1.0);
  f.pause_s = r.range(pa, "pause_s", "path.pause_s", f.pause_s, 0.1, 30.0);
  f.speed_change = r.range(pa, "speed_change", "path.speed_change", f.speed_change, 0.3, 3.0);
  f.wall_clearance = r.number(pa, "wall_clearance", "path.wall_clearance", f.wall_clearance, 0.5, 5.0);

  const YAML::Node ap = root["appearance"];
  r.only(ap, "appearance", {"person_height", "light_intensity", "light_elevation_deg"});
  f.person_height = r.range(ap, "person_height", "appearance.person_height", f.person_height, 1.0, 2.2);
  f.light_intensity = r.range(ap, "light_intensity", "appearance.light_intensity", f.light_intensity, 0.05, 1.25);
  f.light_elevation_deg = r.range(ap, "light_elevation_deg", "appearance.light_elevation_deg", f.light_elevation_deg, 5.0, 90.0);

  f.episodes = static_cast<int>(r.number(root, "episodes", "episodes", f.episodes, 1, 1e6));
  const YAML::Node fe = root["feasibility"];
  r.only(fe, "feasibility", {"episodes", "min_success", "draws"});
  f.check_episodes = static_cast<int>(r.number(fe, "episodes", "feasibility.episodes", f.check_episodes, 1, 1e4));
  f.check_min_success = r.number(fe, "min_success", "feasibility.min_success", f.check_min_success, 0.0, 1.0);
  f.check_draws = static_cast<int>(r.number(fe, "draws", "feasibility.draws", f.check_draws, 1, 1e4));
  return f;
}

std::string resolve_family(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || fs::path(name_or_path).extension() == ".yaml") {
    if (fs::exists(name_or_path)) return name_or_path;
    throw ScenarioError(name_or_path + ": family file does not exist");
  }
  std::string searched;
  for (const auto& dir : scenario_search_path()) {
    const fs::path p = fs::path(dir) / "families" / (name_or_path + ".yaml");
    if (fs::exists(p)) return p.string();
    searched += (searched.empty() ? "" : ", ") + (fs::path(dir) / "families").string();
  }
  throw ScenarioError("unknown scenario family '" + name_or_path + "' (searched " + searched + ")");
}

const Split& find_split(const Family& family, const std::string& name) {
  std::string known;
  for (const auto& s : family.splits) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw ScenarioError(family.file + ": family " + family.name + " has no split '" + name + "' (its splits: " + known + ")");
}

const Split& split_of(const Family& family, std::uint64_t seed) {
  for (const auto& s : family.splits)
    if (s.contains(seed)) return s;
  throw ScenarioError(family.file + ": seed " + std::to_string(seed) + " lies in no split of family " + family.name);
}

const Split& split_for(const Family& family, const std::string& split_name, std::uint64_t seed) {
  const Split& split = find_split(family, split_name);
  if (!split.contains(seed))
    throw ScenarioError("family " + family.name + ": seed " + std::to_string(seed) + " is outside its " + split.name +
                        " split [" + std::to_string(split.first) + ", " + std::to_string(split.last) + "]");
  return split;
}

}  // namespace follow::scenario
