#pragma once
// A teacher that keeps clear of walls and obstacles: the oracle follower on ground truth
// (oracle.hpp), which knows nothing of obstacles, with a check of the way ahead on a
// plan view of the world's solids. Learning only: it labels the learner's steps.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "follow_scenario/world.hpp"
#include "follow_episode/pose.hpp"
#include "follow_policies/oracle.hpp"

namespace follow::policies {

/// The walls and obstacles of a world seen from above: boxes (by their yaw about z) and
/// cylinders standing upright. The floor, and solids tilted out of upright, are left out.
class ClearanceMap {
 public:
  explicit ClearanceMap(const scenario::World& world);
  /// Distance in the plane from `p` to the nearest wall or obstacle, 0 inside one; a large
  /// number in a world without any.
  double clearance(const Eigen::Vector2d& p) const;
  std::size_t size() const { return boxes_.size() + circles_.size(); }

 private:
  struct Box {
    Eigen::Vector2d centre, half;
    double cos_yaw, sin_yaw;
  };
  struct Circle {
    Eigen::Vector2d centre;
    double radius;
  };
  std::vector<Box> boxes_;
  std::vector<Circle> circles_;
};

/// The maps of `envs` environments from `worlds`: one file for all, or one per environment;
/// each file is read once. Any other count throws, naming `flag`.
std::vector<ClearanceMap> load_clearance_maps(const std::vector<std::string>& worlds, std::size_t envs,
                                              const std::string& flag);

struct SafeTeacherOptions {
  double clearance = 0.42;  ///< m from the robot's centre: TIAGo's 0.27 m footprint and 0.15 m to spare
  double lookahead = 0.8;   ///< m of the way ahead checked before walking (two steps of 0.4 m)
  double follow_distance = kFollowDistance;  ///< the oracle's (oracle_action)
  double turn_threshold = kTurnThreshold;
  double turn_step = 0.35;  ///< rad a turn action turns in one control period (0.7 rad/s for 0.5 s)
};

/// The oracle's action, but for two cases. It is to walk, and walking would bring the
/// robot closer than `clearance` to a wall or an obstacle within `lookahead` (and closer
/// than it is now): then the turn whose way ahead is clear after fewer turn steps, toward
/// the person on a tie or where neither clears within half a turn. Or it is to turn toward
/// a person farther than the following distance and less than 90 degrees off, whose way is
/// blocked while the way ahead is clear: then walk on, past the obstacle.
int safe_oracle_action(const episode::Pose2& robot, const Eigen::Vector3d& person, const ClearanceMap& map,
                       const SafeTeacherOptions& options = {});

}  // namespace follow::policies
