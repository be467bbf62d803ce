#pragma once
// Procedural scenarios made real: a drawn scenario is written, loaded back through
// libsdformat and yaml-cpp, and kept only if the oracle follower (ground truth, no
// camera) succeeds on enough of its episodes; else the next draw of the same seed is
// tried. The check's figures are kept beside the scenario.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "follow_scenario/procedural.hpp"
#include "orchestrator/exits.hpp"
#include "sim_bridge/robot_model.hpp"

namespace follow::orchestrator {

/// The oracle's episodes of one scenario, judged as reward_monitor judges them.
struct OracleCheck {
  int episodes = 0;
  int successes = 0;
  std::map<std::string, int> causes;  ///< failure cause -> episodes
  double mean_reward = 0.0;           ///< Eq. 1, accumulated, over the episodes
  double mean_length = 0.0;           ///< steps
  double success_rate() const { return episodes > 0 ? static_cast<double>(successes) / episodes : 0.0; }
};

/// Episodes 0 .. episodes-1 of `scenario` under its own seed, driven by the oracle.
OracleCheck check_with_oracle(const scenario::Scenario& scenario, const sim::RobotModel& robot, int episodes);

/// Episode `episode` of a run seeded `seed` on `scenario`, its logged `actions` (a digit
/// each) played again on ground truth and judged as reward_monitor judges them, with the
/// safe teacher (on the scenario's world, keeping `teacher_clearance` m, with a lead of
/// `teacher_lead` s: follow_policies::PersonLead) asked at every
/// state. It stops where the judge ends the episode or where the actions run out; a digit
/// that is not an action throws std::runtime_error naming it.
TrackedEpisode track_episode(const scenario::Scenario& scenario, const sim::RobotModel& robot, std::uint64_t seed,
                             std::uint32_t episode, const std::string& actions, double teacher_clearance = 0.42,
                             double teacher_lead = 0.0);

/// One kept scenario: its files in a folder, the draw that was kept and the check.
struct CheckedScenario {
  scenario::GeneratedScenario generated;
  scenario::Scenario scenario;  ///< the kept draw as loaded back from its files in the folder
  int draws = 0;  ///< draws tried, the kept one included
  OracleCheck check;
  std::string check_json;  ///< the check's figures, as written beside the scenario
};

/// Draws `seed` of `split` until the oracle check passes, writing each draw's world and
/// YAML into `dir` (the last draw's stay); throws ScenarioError when no draw passes
/// within the family's feasibility.draws, naming the seed and the last draw's figures.
CheckedScenario generate_checked(const scenario::Family& family, const std::string& split, std::uint64_t seed,
                                 const sim::RobotModel& robot, const std::string& dir);

/// Generates seeds [first, first + count) of `split` into `out` with their maps, their
/// check files and index.csv. All or nothing: the files are made in a staging folder
/// beside `out` and moved in at the end; a failure leaves `out` as it was. Progress goes
/// to stderr. Returns the scenario files in seed order. With `skip_infeasible` (training
/// worlds), a seed with no feasible draw is passed over and the next taken, until `count`
/// worlds are kept or the split ends; otherwise it fails the whole.
std::vector<std::string> generate_split(const scenario::Family& family, const std::string& split, std::uint64_t first,
                                        int count, const std::string& out, bool quiet = false,
                                        bool skip_infeasible = false);

/// The folder of checked worlds kept between runs: $FOLLOW_WORLD_CACHE, else
/// $XDG_CACHE_HOME/follow/worlds, else ~/.cache/follow/worlds; empty (no cache) where
/// FOLLOW_WORLD_CACHE is "off" or no home is known.
std::string world_cache_dir();

/// Whether the world cache holds the first `count` worlds of family `family_name`'s
/// train split as `orchestrator train --train-worlds` makes them; not checked (for an
/// estimate of what a run will spend generating).
bool train_worlds_cached(const std::string& family_name, int count);

/// generate_split through `cache` (a folder of earlier results; empty: none): a result
/// for the same family, split, seeds and skipping is copied into `out` once every world
/// in it is regenerated from its seed and kept draw and found byte-identical (the
/// oracle's check, the slow part, is reused); else the split is generated and the cache
/// (re)filled. A cache that cannot be written costs a one-line warning, not the run.
/// `from_cache`, if given, says which happened.
std::vector<std::string> generate_split_cached(const scenario::Family& family, const std::string& split,
                                               std::uint64_t first, int count, const std::string& out,
                                               const std::string& cache, bool quiet = false,
                                               bool skip_infeasible = false, bool* from_cache = nullptr);

/// A picture sheet: each scenario's map beside the robot's first camera frame of its
/// episode 0, `columns` pairs a row, a caption above each; written as PNG (throws on failure).
void write_scenario_sheet(const std::vector<std::string>& files, const std::vector<std::string>& captions,
                          const std::string& out, int columns);

}  // namespace follow::orchestrator
