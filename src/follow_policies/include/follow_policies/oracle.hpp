#pragma once
// The oracle follower on ground truth: the reference every learned policy is measured
// against, and the controller the classical baselines drive with.
#include <Eigen/Core>

#include "follow_episode/pose.hpp"

namespace follow::policies {

/// Turn toward the person when it is more than `turn_threshold` rad off the heading, else
/// walk when farther than `distance`, else turn toward it. An index into
/// episode::kPaperActions.
int oracle_action(const episode::Pose2& robot, const Eigen::Vector3d& person, double distance = 2.0,
                  double turn_threshold = 0.25);

/// Where a teacher that leads aims: toward where the person will be `lead` s ahead along
/// the velocity they kept since the previous state, at the distance they stand now, so that
/// the oracle's rule turns the way they are going and walks as before. With lead 0 (the
/// oracle's own) or at an episode's first state, the person where they are. One per
/// environment, fed every state in order.
class PersonLead {
 public:
  explicit PersonLead(double lead = 0.0) : lead_(lead) {}
  /// The point to follow at sim time `t` (s), the person standing at `now` and the robot at
  /// `robot`; `start` marks an episode's first state, which forgets the state before.
  Eigen::Vector3d operator()(double t, const episode::Pose2& robot, const Eigen::Vector3d& now, bool start);
  double lead() const { return lead_; }

 private:
  double lead_;
  bool have_ = false;
  double t_ = 0.0;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
};

}  // namespace follow::policies
