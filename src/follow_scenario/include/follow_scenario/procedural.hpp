#pragma once
// Procedural scenario families: a family file (YAML) names the ranges a world is drawn
// from and fixes seed ranges for its splits (train, validation, test). One seed of a
// split gives one complete scenario: an SDF world (rooms of rectangle, L, U, T shapes or
// two rooms joined by a corridor; boxes and cylinders clear of the person's path; the
// person as a Gazebo actor whose <script> walks a loop, an eight, a smooth curve, an
// out-and-back path or a Gazebo-style script that turns on the spot) and its scenario
// YAML. The text is a pure function of (family, split, seed, draw): byte-identical on
// every run. Whether a draw is feasible (an oracle follows it) is checked by the caller,
// which draws again (draw + 1) when it is not.
//
//   family: rooms-v1
//   version: 1
//   splits: {train: [0, 9999], validation: [10000, 10999], test: [20000, 20999]}
//   room: {shapes: [rectangle, l, u, t, rooms], size: [6, 16], wall_height: 2.5,
//          wall_brightness: [0.3, 0.95], floor_brightness: [0.2, 0.8]}
//   obstacles: {count: [0, 8], size: [0.3, 1.2], path_clearance: 0.7}
//   path: {kinds: [loop, eight, curve, out_and_back, gazebo_script], turn_deg: [20, 170],
//          speed: [0.45, 0.75], pause_probability: 0.3, pause_s: [1, 3],
//          speed_change: [0.7, 1.3], wall_clearance: 0.9}
//   appearance: {person_height: [1.5, 1.9], light_intensity: [0.45, 1.25],
//                light_elevation_deg: [30, 80]}
//   episodes: 4
//   feasibility: {episodes: 10, min_success: 0.9, draws: 25}
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "follow_scenario/scenario.hpp"

namespace follow::scenario {

struct Split {
  std::string name;
  std::uint64_t first = 0, last = 0;  ///< seeds, both included
  bool contains(std::uint64_t seed) const { return seed >= first && seed <= last; }
};

struct Family {
  std::string file;
  std::string name;
  int version = 1;
  std::string description;
  std::vector<Split> splits;
  // room
  std::vector<std::string> room_shapes{"rectangle", "l", "u", "t", "rooms"};
  Range room_size{6.0, 16.0};  ///< m, the longer side of the room's bounding box
  double wall_height = 2.5;
  Range wall_brightness{0.3, 0.95};
  Range floor_brightness{0.2, 0.8};
  // obstacles
  Range obstacle_count{0, 8};
  Range obstacle_size{0.3, 1.2};  ///< m, a box's side or a cylinder's diameter
  double obstacle_path_clearance = 0.7;  ///< m from the person's path and the follower's cut
  // the person's path
  std::vector<std::string> path_kinds{"loop", "eight", "curve", "out_and_back", "gazebo_script"};
  Range turn_deg{20.0, 170.0};
  Range person_speed{0.45, 0.75};  ///< m/s
  double pause_probability = 0.3;
  Range pause_s{1.0, 3.0};
  Range speed_change{0.7, 1.3};  ///< factor on the walking speed, per stretch of the path
  double wall_clearance = 0.9;   ///< m from the path to a wall
  // appearance
  Range person_height{1.5, 1.9};
  Range light_intensity{0.45, 1.25};  ///< the sun's diffuse over 0.8 (SDF caps diffuse at 1)
  Range light_elevation_deg{30.0, 80.0};
  // evaluation and feasibility
  int episodes = 4;
  int check_episodes = 10;
  double check_min_success = 0.9;
  int check_draws = 25;
};

/// Loads and validates a family file; throws ScenarioError "FILE:LINE:COL: key: what".
Family load_family(const std::string& path);

/// A family file from a name ("rooms-v1", looked up in families/ of each scenario
/// directory) or a path; throws ScenarioError listing the places searched.
std::string resolve_family(const std::string& name_or_path);

/// The split named `name`; throws ScenarioError naming the family's splits.
const Split& find_split(const Family& family, const std::string& name);

/// The split named `split` when `seed` lies in it; throws ScenarioError naming the split's
/// range otherwise (or the family's splits, for an unknown name).
const Split& split_for(const Family& family, const std::string& split, std::uint64_t seed);

/// The split `seed` lies in; throws ScenarioError when it lies in none.
const Split& split_of(const Family& family, std::uint64_t seed);

/// One drawn scenario, as text ready to be written side by side in one folder.
struct GeneratedScenario {
  std::string name;        ///< FAMILY-SEED
  std::string world_file;  ///< NAME.world
  std::string yaml_file;   ///< NAME.yaml
  std::string sdf;
  std::string yaml;
  std::vector<std::pair<std::string, std::string>> tags;  ///< also in the YAML
};

/// Draw `draw` (0 first) of `seed` in `split`. Throws ScenarioError when the seed lies
/// outside the split, and when this draw finds no path that fits its room (the caller
/// draws again).
GeneratedScenario generate_scenario(const Family& family, const std::string& split, std::uint64_t seed, int draw);

}  // namespace follow::scenario
