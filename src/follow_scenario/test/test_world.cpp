#include <gtest/gtest.h>

#include <cstdlib>

#include "expect_error.hpp"

#include "follow_scenario/world.hpp"

namespace follow::scenario {
namespace {

void expect_error(const std::string& file, std::initializer_list<const char*> parts) {
  follow::scenario::expect_error(file, parts, [](const std::string& f) { validate_world(load_world(f)); });
}

TEST(World, GazeboStyleActorWorldLoads) {
  const World w = load_world(data("gazebo_style_actor.world"));
  validate_world(w);
  EXPECT_EQ(w.name, "default");
  EXPECT_TRUE(w.has_floor());
  ASSERT_EQ(w.lights.size(), 1u);
  EXPECT_EQ(w.lights[0].name, "sun");
  EXPECT_TRUE(w.lights[0].directional);
  const Actor& a = w.actor();
  EXPECT_EQ(a.name, "actor");
  EXPECT_TRUE(a.interpolate_x);
  EXPECT_TRUE(a.script.loop);          // SDF defaults
  EXPECT_TRUE(a.script.auto_start);
  EXPECT_DOUBLE_EQ(a.script.delay_start, 0.0);
  ASSERT_EQ(a.script.trajectories.size(), 1u);
  const auto& t = a.script.trajectories[0];
  ASSERT_EQ(t.waypoints.size(), 5u);
  EXPECT_DOUBLE_EQ(t.duration(), 7.5);
  EXPECT_DOUBLE_EQ(t.waypoints[1].X_WA.translation().y(), -2.0);
}

TEST(World, WorkspaceWorldsHaveWallsObstaclesAndAnActor) {
  const World room = load_world(FOLLOW_SCENARIOS_DIR "/worlds/training_room.world");
  validate_world(room);
  int walls = 0;
  for (const auto& s : room.solids) walls += s.role == SolidRole::kWall;
  EXPECT_EQ(walls, 4);
  const Eigen::Vector4d e = room.extent_xy();
  EXPECT_NEAR(e[0], -4.1, 1e-5);  // yaws are written rounded to 1e-6 rad
  EXPECT_NEAR(e[3], 4.1, 1e-5);

  const World big = load_world(FOLLOW_SCENARIOS_DIR "/worlds/irregular_room.world");
  int obstacles = 0, cylinders = 0;
  for (const auto& s : big.solids) {
    obstacles += s.role == SolidRole::kObstacle;
    cylinders += s.shape == SolidShape::kCylinder;
  }
  EXPECT_EQ(obstacles, 4);
  EXPECT_EQ(cylinders, 2);
  EXPECT_NEAR(big.actor("person").script.duration(), 65.636, 1e-3);
}

TEST(World, MalformedInputFailsWithFileLineAndReason) {
  expect_error("broken_xml.world", {"broken_xml.world"});
  expect_error("no_actor.world", {"no_actor.world", "no <actor>"});
  expect_error("no_floor.world", {"no_floor.world", "no floor"});
  expect_error("times_not_increasing.world", {"times_not_increasing.world:10", "does not increase"});
  expect_error("unknown_include.world", {"unknown_include.world", "no_such_model_anywhere"});
  expect_error("no_such_file.world", {"no_such_file.world", "does not exist"});
}

TEST(World, RolesComeFromModelNames) {
  EXPECT_EQ(classify_role("ground_plane", SolidShape::kPlane), SolidRole::kFloor);
  EXPECT_EQ(classify_role("floor_tiles", SolidShape::kBox), SolidRole::kFloor);
  EXPECT_EQ(classify_role("wall_north", SolidShape::kBox), SolidRole::kWall);
  EXPECT_EQ(classify_role("cabinet", SolidShape::kBox), SolidRole::kObstacle);
}

}  // namespace
}  // namespace follow::scenario
