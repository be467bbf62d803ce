#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "follow_policies/clearance.hpp"

namespace follow::policies {
namespace {

scenario::Solid box(double x, double y, double sx, double sy, double yaw = 0.0) {
  scenario::Solid s;
  s.role = scenario::SolidRole::kObstacle;
  s.shape = scenario::SolidShape::kBox;
  s.X_WS = Eigen::Translation3d(x, y, 0.5) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  s.size = {sx, sy, 1.0};
  return s;
}

scenario::Solid cylinder(double x, double y, double r) {
  scenario::Solid s;
  s.role = scenario::SolidRole::kObstacle;
  s.shape = scenario::SolidShape::kCylinder;
  s.X_WS = Eigen::Isometry3d(Eigen::Translation3d(x, y, 0.5));
  s.size = {2 * r, 2 * r, 1.0};
  return s;
}

scenario::World world_of(std::vector<scenario::Solid> solids) {
  scenario::World w;
  w.solids = std::move(solids);
  return w;
}

TEST(ClearanceMap, IsTheDistanceToTheNearestWallOrObstacleInThePlane) {
  scenario::Solid floor = box(0, 0, 20, 20);
  floor.role = scenario::SolidRole::kFloor;
  const ClearanceMap map(world_of({floor, box(2, 0, 1, 1), cylinder(0, 3, 0.5), box(-3, 0, 2, 0.2, M_PI / 4)}));
  EXPECT_EQ(map.size(), 3u) << "the floor is not in the way";
  EXPECT_NEAR(map.clearance({0, 0}), 1.5, 1e-9);     // to the box's near face
  EXPECT_NEAR(map.clearance({2, 0.2}), 0.0, 1e-9);   // inside it
  EXPECT_NEAR(map.clearance({3, 1}), std::hypot(0.5, 0.5), 1e-9);  // to its corner
  EXPECT_NEAR(map.clearance({0.4, 3}), 0.0, 1e-9);   // inside the cylinder
  EXPECT_NEAR(map.clearance({0, 4}), 0.5, 1e-9);
  // The turned box: its long axis runs along x = y through (-3, 0); a point on that axis
  // 2 m from the centre is 1 m past its end.
  EXPECT_NEAR(map.clearance({-3 + std::sqrt(2.0), std::sqrt(2.0)}), 1.0, 1e-9);
  EXPECT_GT(ClearanceMap(world_of({})).clearance({0, 0}), 1e6);
}

TEST(ClearanceMap, LoadsOneWorldForAllOrOnePerEnvironment) {
  const std::string room = FOLLOW_SCENARIOS_WORLDS "/training_room.world";
  const std::string l_room = FOLLOW_SCENARIOS_WORLDS "/training_l_room.world";
  const auto shared = load_clearance_maps({room}, 3, "--world");
  ASSERT_EQ(shared.size(), 3u);
  const ClearanceMap alone(scenario::load_world(room));
  for (const auto& m : shared) EXPECT_EQ(m.clearance({0.3, -0.7}), alone.clearance({0.3, -0.7}));
  const auto each = load_clearance_maps({room, l_room}, 2, "--world");
  EXPECT_EQ(each[1].size(), ClearanceMap(scenario::load_world(l_room)).size());
  try {
    load_clearance_maps({room, l_room}, 3, "--teacher-world");
    FAIL() << "two files for three environments";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--teacher-world: 2 files for 3 environments"), std::string::npos) << e.what();
  }
}

TEST(SafeTeacher, IsTheOracleWhereNothingIsInTheWay) {
  const ClearanceMap empty(world_of({}));
  const ClearanceMap far(world_of({box(50, 50, 1, 1)}));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-5, 5), a(-M_PI, M_PI);
  for (int i = 0; i < 2000; ++i) {
    const episode::Pose2 robot{u(rng), u(rng), a(rng)};
    const Eigen::Vector3d person(u(rng), u(rng), 0);
    EXPECT_EQ(safe_oracle_action(robot, person, empty), oracle_action(robot, person));
    EXPECT_EQ(safe_oracle_action(robot, person, far), oracle_action(robot, person));
  }
}

TEST(SafeTeacher, TurnsAwayFromAnObstacleAheadTheShorterWayRound) {
  // The person 4 m ahead; a box 0.6 m ahead, mostly right of the way.
  const episode::Pose2 robot{0, 0, 0};
  const Eigen::Vector3d person(4, 0, 0);
  ASSERT_EQ(oracle_action(robot, person), 0) << "the oracle walks into it";
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({box(1.0, -0.3, 0.4, 0.8)}))), 1);
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({box(1.0, 0.3, 0.4, 0.8)}))), 2);
  // Straight ahead: a tie, turned toward the person's side (here left, bearing 0).
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({cylinder(1.0, 0, 0.3)}))), 1);
  // 2 m ahead is beyond the check: walk.
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({cylinder(2.0, 0, 0.3)}))), 0);
}

TEST(SafeTeacher, WalksOnPastAnObstacleThatBlocksTheWayToThePerson) {
  // Heading 0.5 rad left of the person, whose way is blocked by a box; the way ahead is clear.
  const episode::Pose2 robot{0, 0, 0.5};
  const Eigen::Vector3d person(4, 0, 0);
  ASSERT_EQ(oracle_action(robot, person), 2) << "the oracle turns back toward the box";
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({box(1.2, -0.2, 0.4, 0.4)}))), 0);
  // Unblocked, it turns toward the person as the oracle does.
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({box(0.9, 3, 0.4, 0.4)}))), 2);
}

TEST(SafeTeacher, MovingAwayFromAWallItIsAlreadyTooCloseToIsAllowed) {
  // 0.3 m in front of a wall behind the robot, walking away from it toward the person.
  const episode::Pose2 robot{0, 0, 0};
  const Eigen::Vector3d person(4, 0, 0);
  EXPECT_EQ(safe_oracle_action(robot, person, ClearanceMap(world_of({box(-0.4, 0, 0.2, 4)}))), 0);
}

TEST(PersonLead, TurnsTheWayThePersonGoesWhereTheOracleWouldTurnEitherWay) {
  const episode::Pose2 origin{0.0, 0.0, 0.0};
  // Close ahead of the robot and walking right: the plain oracle turns left toward where
  // the person stands; the leading one turns right, the way they are going, aiming that
  // way as far off as the person stands now.
  PersonLead lead(0.5);
  const Eigen::Vector3d before(1.2, 0.25, 0.0), now(1.2, 0.05, 0.0);
  EXPECT_TRUE(lead(10.0, origin, before, true).isApprox(before)) << "no velocity yet at the first state";
  const Eigen::Vector3d aim = lead(10.5, origin, now, false);
  EXPECT_NEAR(aim.norm(), now.norm(), 1e-12);
  EXPECT_NEAR(std::atan2(aim.y(), aim.x()), std::atan2(-0.15, 1.2), 1e-12) << "0.4 m/s to the right, 0.5 s on";
  EXPECT_EQ(oracle_action(origin, now), 1);
  EXPECT_EQ(oracle_action(origin, aim), 2);
  EXPECT_TRUE(lead(11.0, origin, now, false).isApprox(now)) << "standing still: where they are";
  EXPECT_TRUE(lead(11.5, origin, before, true).isApprox(before)) << "a new episode does not take the last one's state";
  // Where the rule has a reason of its own it is left alone: the person farther than 2 m
  // (walk), or more than 0.25 rad off the heading (turn toward them).
  lead(12.0, origin, Eigen::Vector3d(2.5, 0.25, 0.0), false);
  EXPECT_TRUE(lead(12.5, origin, Eigen::Vector3d(2.5, 0.05, 0.0), false).isApprox(Eigen::Vector3d(2.5, 0.05, 0.0)));
  lead(13.0, origin, Eigen::Vector3d(1.0, 0.6, 0.0), false);
  EXPECT_TRUE(lead(13.5, origin, Eigen::Vector3d(1.0, 0.4, 0.0), false).isApprox(Eigen::Vector3d(1.0, 0.4, 0.0)));
  // The robot's heading counts: facing left, a person to its right beyond the threshold.
  lead(14.0, {0.0, 0.0, 0.5}, before, false);
  EXPECT_TRUE(lead(14.5, {0.0, 0.0, 0.5}, now, false).isApprox(now));
  PersonLead none;
  none(0.0, origin, before, true);
  EXPECT_TRUE(none(0.5, origin, now, false).isApprox(now)) << "lead 0 is the oracle's own";
}

}  // namespace
}  // namespace follow::policies
