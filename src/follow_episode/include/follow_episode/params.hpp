#pragma once
// What judges an episode, defined once: the paper's Eq. 1 parameters (its Table 3) and
// when an episode ends. A scenario file sets them, the judge applies them, the orchestrator
// records them, all with these types.
#include <cmath>
#include <string_view>

namespace follow::episode {

/// What alpha in Eq. 1 is: the person's bearing in the robot frame (the default), or the
/// paper's literal wording, the angle between the person's and the robot's x-axes.
enum class AlphaMode { kBearing, kHeadingDifference };

/// Parses "bearing" or "heading"; throws std::invalid_argument naming the text.
AlphaMode parse_alpha_mode(std::string_view text);
const char* to_string(AlphaMode mode);

/// Eq. 1: r = A - B (d - |p_RH|)^2 - C |alpha|.
struct RewardParams {
  double A = 10.0;  ///< reward at the ideal distance, straight ahead
  double B = 5.0;   ///< weight of the squared distance error, 1/m^2
  double C = 10.0;  ///< weight of |alpha|, 1/rad
  double d = 2.0;   ///< ideal following distance, m
  AlphaMode alpha = AlphaMode::kBearing;
  friend bool operator==(const RewardParams& a, const RewardParams& b) {
    return a.A == b.A && a.B == b.B && a.C == b.C && a.d == b.d && a.alpha == b.alpha;
  }
};

/// Failure: the person lost (farther than lost_distance, or outside the camera's
/// horizontal field of view) for lost_steps_limit steps in a row, or a collision. Success:
/// max_steps steps without failure.
struct TerminationParams {
  double lost_distance = 5.0;                ///< m; farther counts as lost
  double camera_hfov = 58.0 * M_PI / 180.0;  ///< rad; the URDF camera's (the judge's own; not in scenario files)
  int lost_steps_limit = 10;                 ///< consecutive lost steps that fail the episode
  int max_steps = 150;                       ///< steps of a successful episode
  bool fail_on_collision = true;
  /// The same termination, the camera aside (a scenario's part of it).
  friend bool same_rules(const TerminationParams& a, const TerminationParams& b) {
    return a.lost_distance == b.lost_distance && a.lost_steps_limit == b.lost_steps_limit &&
           a.max_steps == b.max_steps && a.fail_on_collision == b.fail_on_collision;
  }
};

}  // namespace follow::episode
