#pragma once
// The robot's base in Bullet: a cylinder driven by the commanded twist in fixed substeps,
// swept against the world's walls and obstacles and the person, so that it stops at
// whatever it hits (never tunnels through) and every touch is reported.
// PhysicsWorld holds the static world (built once); reset() starts an episode cheaply.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "follow_episode/pose.hpp"
#include "follow_scenario/world.hpp"
#include "sim_bridge/robot_model.hpp"

namespace follow::sim {

struct PhysicsParams {
  double substep = 1.0 / 240.0;  ///< s
  double person_radius = 0.22;   ///< m, the person's body as a cylinder
  double person_height = 1.7;    ///< m
  double skin = 0.002;           ///< m kept between the robot and what stops it
};

enum class ContactKind : std::uint8_t { kWall = 1, kObstacle = 2, kPerson = 3 };

struct ContactEvent {
  std::string other;              ///< solid name, or "person"
  ContactKind kind = ContactKind::kWall;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< world frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< pointing at the robot
  double depth = 0.0;             ///< penetration, m (0 when touching)
};

/// Planar pose of the base footprint.
using BasePose = episode::Pose2;
/// The base footprint's frame in the world: X_WB.
Eigen::Isometry3d isometry(const BasePose& pose);

struct StepResult {
  BasePose pose;
  double linear = 0.0;    ///< m/s actually achieved over the step
  double angular = 0.0;   ///< rad/s
  std::vector<ContactEvent> contacts;
};

class PhysicsWorld {
 public:
  PhysicsWorld(const scenario::World& world, const RobotModel& robot, const PhysicsParams& params = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  /// A new episode: the robot at `pose`, the person at (x, y).
  void reset(const BasePose& pose, const Eigen::Vector2d& person_xy);
  /// Moves the person's body (its pose at the time the coming step ends).
  void set_person(const Eigen::Vector2d& person_xy);
  /// Applies the twist (clamped to the robot's limits) for `duration` s, in substeps.
  StepResult step(double linear, double angular, double duration);
  const BasePose& pose() const { return pose_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RobotModel robot_;
  PhysicsParams params_;
  BasePose pose_;
};

}  // namespace follow::sim
