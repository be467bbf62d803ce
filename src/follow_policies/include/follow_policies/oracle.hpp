#pragma once
// The oracle follower on ground truth: the reference every learned policy is measured
// against, and the controller the classical baselines drive with.
#include <Eigen/Core>

#include "follow_episode/pose.hpp"

namespace follow::policies {

/// The oracle's rule's two numbers: the distance it follows at, m, and how far off the
/// heading the person may be before it turns toward them, rad.
inline constexpr double kFollowDistance = 2.0;
inline constexpr double kTurnThreshold = 0.25;

/// The person's bearing from the robot's heading, rad in (-pi, pi], left positive.
double bearing_to(const episode::Pose2& robot, const Eigen::Vector3d& person);

/// Turn toward the person when it is more than `turn_threshold` rad off the heading, else
/// walk when farther than `distance`, else turn toward it. An index into
/// episode::kPaperActions.
int oracle_action(const episode::Pose2& robot, const Eigen::Vector3d& person, double distance = kFollowDistance,
                  double turn_threshold = kTurnThreshold);

/// Where a teacher that leads aims. Where the oracle's rule turns whichever way the person
/// stands only because they are close and nearly straight ahead (within `distance` and
/// `turn_threshold`), it aims instead toward where they will be `lead` s ahead along the
/// velocity they kept since the previous state, at the distance they stand now: so it turns
/// the way they are going. Everywhere else, with lead 0 (the oracle's own) and at an
/// episode's first state, it aims at the person where they are. One per environment, fed
/// every state in order.
class PersonLead {
 public:
  explicit PersonLead(double lead = 0.0, double distance = kFollowDistance, double turn_threshold = kTurnThreshold)
      : lead_(lead), distance_(distance), turn_threshold_(turn_threshold) {}
  /// The point to follow at sim time `t` (s), the person standing at `now` and the robot at
  /// `robot`; `start` marks an episode's first state, which forgets the state before.
  Eigen::Vector3d operator()(double t, const episode::Pose2& robot, const Eigen::Vector3d& now, bool start);

 private:
  double lead_, distance_, turn_threshold_;
  bool have_ = false;
  double t_ = 0.0;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
};

}  // namespace follow::policies
