// The vision follower on frames the simulator renders: the person where the geometry puts
// them, the detector's estimate of bearing and distance, and the controller on it.
#include "follow_policies/vision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "follow_scenario/world.hpp"
#include "sim_bridge/renderer.hpp"
#include "sim_bridge/robot_model.hpp"

namespace follow::policies {
namespace {

class Vision : public ::testing::Test {
 protected:
  Vision()
      : robot_(sim::load_robot_model(FOLLOW_DEFAULT_URDF)),
        world_(scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world")),
        renderer_(sim::make_osmesa_renderer(world_, sim::render_options(robot_.camera))),
        follower_(VisionOptions{robot_.camera.horizontal_fov}) {}

  // The robot at the origin facing +x; the person `distance` m away at `bearing`, walking
  // away from the robot at walk phase `phase`.
  std::optional<Detection> look(double distance, double bearing, double phase = 0.3) {
    sim::FrameState s;
    s.X_WC = robot_.camera.X_BC;
    s.X_WH.translation() = Eigen::Vector3d(distance * std::cos(bearing), distance * std::sin(bearing), 0);
    s.X_WH.linear() = Eigen::AngleAxisd(bearing, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.walk_phase = phase;
    s.appearance = sim::default_appearance(world_);
    renderer_->render(s, rgb_);
    return follower_.detect(rgb_.data(), 128, 128);
  }

  sim::RobotModel robot_;
  scenario::World world_;
  std::unique_ptr<sim::Renderer> renderer_;
  VisionFollower follower_;
  std::vector<std::uint8_t> rgb_;
};

TEST_F(Vision, BearingAndDistanceOfARenderedPersonAreEstimated) {
  int found = 0, tried = 0;
  for (double distance : {1.8, 2.2, 2.8})
    for (double bearing : {-0.3, -0.15, 0.0, 0.15, 0.3})
      for (double phase : {0.0, 0.4}) {
        ++tried;
        const auto d = look(distance, bearing, phase);
        if (!d) continue;
        ++found;
        EXPECT_NEAR(d->bearing, bearing, 0.12) << "at " << distance << " m, " << bearing << " rad";
        EXPECT_NEAR(d->distance, distance, 0.35 * distance) << "at " << distance << " m, " << bearing << " rad";
      }
  // HOG's people model was trained on photographs; our figure scores low and is missed in
  // about a third of these frames (19 of 30 when this was written). A drop below half is a
  // regression.
  std::printf("HOG found the person in %d of %d frames\n", found, tried);
  EXPECT_GE(found, tried / 2);
}

TEST_F(Vision, AnEmptyRoomHasNoPerson) {
  sim::FrameState s;
  s.X_WC = robot_.camera.X_BC;
  s.person_visible = false;
  s.appearance = sim::default_appearance(world_);
  renderer_->render(s, rgb_);
  EXPECT_FALSE(follower_.detect(rgb_.data(), 128, 128).has_value());
}

TEST_F(Vision, TheControllerTurnsTowardThePersonAndSearchesWhereTheyWereLastSeen) {
  Detection left;
  left.bearing = 0.5;
  left.distance = 2.0;
  EXPECT_EQ(follower_.action(left), 1);  // turn left
  Detection ahead_far;
  ahead_far.distance = 3.0;
  EXPECT_EQ(follower_.action(ahead_far), 0);  // walk
  Detection right = left;
  right.bearing = -0.5;
  EXPECT_EQ(follower_.action(right), 2);
  EXPECT_EQ(follower_.action(std::nullopt), 2);  // lost: keep turning right, where they went
  follower_.reset();
  EXPECT_EQ(follower_.action(std::nullopt), 1);  // nothing known: search on the spot
}

}  // namespace
}  // namespace follow::policies
