#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "follow_scenario/scenario.hpp"
#include "sim_bridge/physics.hpp"

namespace follow::sim {
namespace {

class Physics : public ::testing::Test {
 protected:
  Physics()
      : world_(scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world")),
        robot_(load_robot_model(FOLLOW_DEFAULT_URDF)) {}
  scenario::World world_;
  RobotModel robot_;
};

TEST_F(Physics, ForwardOneSecondMovesPointEightMetres) {
  PhysicsWorld p(world_, robot_);
  p.reset({0, 0, 0}, {-3, -3});
  p.step(0.8, 0.0, 0.5);
  const StepResult r = p.step(0.8, 0.0, 0.5);
  EXPECT_NEAR(r.pose.x, 0.8, 1e-9);
  EXPECT_NEAR(r.pose.y, 0.0, 1e-12);
  EXPECT_NEAR(r.linear, 0.8, 1e-9);
  EXPECT_TRUE(r.contacts.empty());
}

TEST_F(Physics, RotateOneSecondTurnsPointSevenRadians) {
  PhysicsWorld p(world_, robot_);
  p.reset({0, 0, 0}, {-3, -3});
  const StepResult r = p.step(0.0, 0.7, 1.0);
  EXPECT_NEAR(r.pose.yaw, 0.7, 1e-9);
  EXPECT_NEAR(std::hypot(r.pose.x, r.pose.y), 0.0, 1e-12);
  EXPECT_NEAR(r.angular, 0.7, 1e-9);
  // The paper's rotate action also creeps forward at 0.05 m/s, on an arc.
  PhysicsWorld q(world_, robot_);
  q.reset({0, 0, 0}, {-3, -3});
  const StepResult a = q.step(0.05, 0.7, 1.0);
  EXPECT_NEAR(a.pose.yaw, 0.7, 1e-9);
  EXPECT_NEAR(a.pose.x, 0.05 / 0.7 * std::sin(0.7), 1e-9);
}

TEST_F(Physics, DrivingIntoAWallStopsAtTheWallAndReportsIt) {
  PhysicsWorld p(world_, robot_);
  p.reset({3.0, 0.0, 0.0}, {-3, -3});
  StepResult r;
  bool contact = false;
  for (int i = 0; i < 8; ++i) {  // 4 s at 0.8 m/s would carry it 3.2 m, through the wall
    r = p.step(0.8, 0.0, 0.5);
    ASSERT_LE(r.pose.x, 3.9 - robot_.footprint_radius + 1e-9) << "step " << i << ": inside the wall";
    for (const auto& c : r.contacts) {
      contact = true;
      EXPECT_EQ(c.kind, ContactKind::kWall);
      EXPECT_EQ(c.other, "wall_east/link/collision");
    }
  }
  EXPECT_TRUE(contact);
  EXPECT_NEAR(r.pose.x, 3.9 - robot_.footprint_radius, 0.01);
  EXPECT_FALSE(r.contacts.empty());  // still pressed against it
  EXPECT_NEAR(r.linear, 0.0, 1e-3);
}

TEST_F(Physics, ThePersonIsAnObstacleToo) {
  PhysicsWorld p(world_, robot_);
  p.reset({0, 0, 0}, {1.0, 0.0});
  const StepResult r = p.step(0.8, 0.0, 1.0);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].kind, ContactKind::kPerson);
  EXPECT_LE(r.pose.x, 1.0 - 0.22 - robot_.footprint_radius + 1e-9);
  // The person walking into a robot standing still is a contact as well.
  p.reset({0, 0, 0}, {0.3, 0.0});
  EXPECT_EQ(p.step(0.0, 0.0, 0.5).contacts.at(0).kind, ContactKind::kPerson);
}

TEST_F(Physics, SameCommandsSameTrajectoryBitForBit) {
  std::vector<std::pair<double, double>> commands;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> action(0, 2);
  for (int i = 0; i < 120; ++i) {
    const int a = action(rng);
    commands.emplace_back(a == 0 ? 0.8 : 0.05, a == 0 ? 0.0 : (a == 1 ? 0.7 : -0.7));
  }
  auto run = [&] {
    PhysicsWorld p(world_, robot_);
    p.reset({-1, 0.5, 0.3}, {2.5, 2.5});
    std::vector<BasePose> out;
    for (auto [v, w] : commands) out.push_back(p.step(v, w, 0.5).pose);
    return out;
  };
  const auto a = run(), b = run();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].x, b[i].x) << i;
    ASSERT_EQ(a[i].y, b[i].y) << i;
    ASSERT_EQ(a[i].yaw, b[i].yaw) << i;
  }
}

}  // namespace
}  // namespace follow::sim
