#pragma once
// A scenario: a world plus what an episode varies, loaded from a YAML file.
//
//   name: base_square_test          # defaults to the file's stem
//   world: worlds/training_room.world   # relative to the scenario file
//   actor: person                   # optional when the world has one actor
//   episodes: 50
//   seed: 1001
//   control_period: 0.5             # s of simulated time per decision
//   person: {speed: 0.55, stride_length: 1.3, height: 1.72, shirt: [r, g, b], trousers: [r, g, b]}
//   trajectory:                     # optional: replaces the world actor's <script>
//     shape: polygon | eight | waypoints
//     points: [[x, y], ...]         # polygon
//     closed: true                  # polygon
//     centre: [x, y]                # eight
//     half_length: 3.0              # eight
//     yaw_deg: 0                    # eight
//     waypoints: [{time: 0, pose: [x, y, z, roll, pitch, yaw]}, ...]   # waypoints
//     loop: true, delay_start: 0, auto_start: true
//   robot_start: {behind: 2.0, lateral: 0.0, yaw_offset_deg: 0}
//   randomize:
//     person_speed_scale: [0.9, 1.1]
//     start_phase: [0.0, 1.0]      # fraction of the script's loop
//     light_intensity: [0.8, 1.2]
//     light_direction_deg: 15
//     wall_colour_jitter: 0.1
//     floor_colour_jitter: 0.1
//     clothing_colours: true
//     obstacle_colours: false      # every obstacle a colour drawn per episode
//     robot_speed_scale: [0.8, 1.2]  # the base's achieved speed over the commanded one
//     control_period: [0.4, 0.6]     # s an action lasts, drawn per episode (the paper's
//                                    # "action duration"); replaces control_period
//   reward: {A: 10, B: 5, C: 10, d: 2.0, alpha: bearing}
//   termination: {lost_distance: 5.0, lost_steps: 10, max_steps: 150, collisions: true}
//   derived_from: [test_trapezoid]  # a training look-alike of these tests (see README)
//   tags: {room: l, path: loop}     # free-form labels, reported (procedural worlds set them)
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "follow_episode/params.hpp"
#include "follow_scenario/world.hpp"

namespace follow::scenario {

struct Range {
  double lo = 1.0;
  double hi = 1.0;
};

struct RobotStart {
  double behind = 2.0;      ///< m behind the person, measured along the person's path
  double lateral = 0.0;     ///< m to the left of that point on the path
  double yaw_offset = 0.0;  ///< rad, added to the bearing that faces the person
};

struct Randomization {
  Range person_speed_scale{1.0, 1.0};
  Range start_phase{0.0, 0.0};
  Range light_intensity{1.0, 1.0};
  double light_direction_jitter = 0.0;  ///< rad
  double wall_colour_jitter = 0.0;
  double floor_colour_jitter = 0.0;
  bool clothing_colours = false;
  bool obstacle_colours = false;  ///< every obstacle a colour of its own, drawn per episode
  Range robot_speed_scale{1.0, 1.0};  ///< achieved over commanded base speed, per episode
  std::optional<Range> control_period;  ///< s per action, drawn per episode; none: the scenario's
};


/// Free-form labels of a scenario, in file order.
using Tags = std::vector<std::pair<std::string, std::string>>;

/// The value of `key` in `tags`, or "" when absent.
std::string find_tag(const Tags& tags, const std::string& key);

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  World world;
  std::string actor;          ///< name of the actor followed
  ActorScript script;         ///< what it plays (the world's, or the scenario's override)
  /// Every script an episode may play: `script` first, then the alternatives of a
  /// `trajectories:` list, one drawn per episode (a curriculum over trajectories).
  std::vector<ActorScript> scripts;
  double person_speed = 0.55;
  double stride_length = 1.3;
  double person_height = 1.72;  ///< m, the rendered figure's height
  std::optional<Colour> shirt, trousers;  ///< none: the renderer's defaults
  double control_period = 0.5;
  int episodes = 50;
  std::uint64_t seed = 1;
  RobotStart robot_start;
  Randomization randomize;
  episode::RewardParams reward;
  episode::TerminationParams termination;  ///< camera_hfov aside: the camera's, not the scenario's
  /// The tests this scenario was shaped after (a training look-alike); empty for most.
  std::vector<std::string> derived_from;
  /// derived_from as one line, "test_a, test_b"; "" for a scenario that copies no test.
  std::string derived_from_text() const;
  /// Labels in file order (procedural worlds: family, split, room, path, ...).
  Tags tags;
  /// The tag's value, or "" when absent.
  std::string tag(const std::string& key) const { return find_tag(tags, key); }
};

/// Loads and validates a scenario file; throws ScenarioError "FILE:LINE:COL: key: what".
Scenario load_scenario(const std::string& path);

/// The tags of scenario file `path`, read without loading its world (a report over many
/// runs needs their labels only); throws ScenarioError as load_scenario does.
Tags load_scenario_tags(const std::string& path);

/// The scenario files (*.yaml) of a directory, sorted by name.
std::vector<std::string> list_scenario_files(const std::string& dir);

/// Where scenarios are looked up by name: FOLLOW_SCENARIO_PATH (colon-separated), then
/// the workspace's installed scenarios.
std::vector<std::string> scenario_search_path();

/// A scenario file from a name ("base_square") or a path; throws ScenarioError listing
/// the places searched.
std::string resolve_scenario(const std::string& name_or_path);

/// What a variant of a scenario changes (orchestrator eval generalization's protocols).
struct ScenarioVariant {
  std::string name;                      ///< the variant's name
  std::optional<std::uint64_t> seed;     ///< a fresh run seed
  std::optional<Range> robot_speed_scale;
  std::optional<Range> control_period;   ///< s an action lasts, drawn per episode
  std::string note;                      ///< appended to the description
};

/// The YAML of scenario file `file` with `variant` applied and its world named by an
/// absolute path, so the text can be written anywhere; throws ScenarioError.
std::string scenario_variant_yaml(const std::string& file, const ScenarioVariant& variant);

/// The robot's start pose: at `X_WB`, the person's pose `behind` metres back along its
/// path (the path is clear of walls, which a point straight behind need not be), moved
/// `lateral` to its left, facing the person at `X_WH`, plus yaw_offset.
Eigen::Isometry3d robot_start_pose(const Eigen::Isometry3d& X_WB, const Eigen::Isometry3d& X_WH,
                                   const RobotStart& start);

}  // namespace follow::scenario
