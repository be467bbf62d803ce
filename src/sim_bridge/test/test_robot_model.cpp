#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim_bridge/robot_model.hpp"

namespace follow::sim {
namespace {

TEST(RobotModel, TiagoBaseFromTheUrdf) {
  const RobotModel r = load_robot_model(FOLLOW_DEFAULT_URDF);
  EXPECT_DOUBLE_EQ(r.footprint_radius, 0.27);  // 0.54 m across
  EXPECT_NEAR(r.max_linear_speed(), 1.0, 1e-3);
  EXPECT_NEAR(r.camera.horizontal_fov * 180 / M_PI, 58.0, 0.01);
  EXPECT_NEAR(r.camera.vertical_fov() * 180 / M_PI, 58.0, 0.01);  // square 128 x 128 image
  EXPECT_EQ(r.camera.width, 128);
  EXPECT_EQ(r.camera.height, 128);
  // 1.12 m up, looking forward: the optical frame's z is the base's x.
  EXPECT_NEAR(r.camera.X_BC.translation().z(), 1.12, 1e-9);
  EXPECT_NEAR(r.camera.X_BC.translation().x(), 0.225, 1e-9);
  EXPECT_NEAR((r.camera.X_BC.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-4);
  EXPECT_NEAR((r.camera.X_BC.linear().col(1) + Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-4);
}

TEST(RobotModel, AnEditedUrdfGivesThatRobot) {
  std::ifstream in(FOLLOW_DEFAULT_URDF);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    text.replace(at, a.size(), b);
  };
  replace("<horizontal_fov>1.0123</horizontal_fov>", "<horizontal_fov>1.5708</horizontal_fov>");
  replace("<origin xyz=\"-0.062 0 0.27\"/>", "<origin xyz=\"-0.062 0 0.52\"/>");  // torso raised 0.25 m
  const auto path = std::filesystem::temp_directory_path() / ("tiago_edit_" + std::to_string(getpid()) + ".urdf");
  std::ofstream(path) << text;
  const RobotModel r = load_robot_model(path.string());
  std::filesystem::remove(path);
  EXPECT_NEAR(r.camera.horizontal_fov, 1.5708, 1e-12);
  EXPECT_NEAR(r.camera.X_BC.translation().z(), 1.37, 1e-9);
}

TEST(RobotModel, BadUrdfIsAOneLineError) {
  for (const std::string& f : {std::string(FOLLOW_TEST_DATA) + "/broken.urdf", std::string("/no/such.urdf")}) {
    try {
      load_robot_model(f);
      ADD_FAILURE() << f;
    } catch (const RobotModelError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

TEST(RobotModel, TwistsAreClampedToTheWheels) {
  const RobotModel r = load_robot_model(FOLLOW_DEFAULT_URDF);
  EXPECT_NEAR(clamp_twist(r, 3.0, 0.0).x(), r.max_linear_speed(), 1e-12);
  const Eigen::Vector2d keep = clamp_twist(r, 0.8, 0.0);
  EXPECT_DOUBLE_EQ(keep.x(), 0.8);
  const Eigen::Vector2d turn = clamp_twist(r, 0.05, 0.7);  // an action of the paper: unchanged
  EXPECT_DOUBLE_EQ(turn.x(), 0.05);
  EXPECT_DOUBLE_EQ(turn.y(), 0.7);
  const Eigen::Vector2d both = clamp_twist(r, 1.0, 2.0);  // curvature kept
  EXPECT_NEAR(both.y() / both.x(), 2.0, 1e-12);
}

}  // namespace
}  // namespace follow::sim
