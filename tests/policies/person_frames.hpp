#pragma once
// Frames of a person rendered by the simulator's camera, for the vision followers' tests:
// the robot at the origin facing +x, the person `distance` m away at `bearing`, walking
// away from it.
#include <cmath>
#include <memory>
#include <vector>

#include "follow_scenario/world.hpp"
#include "sim_bridge/renderer.hpp"
#include "sim_bridge/robot_model.hpp"

namespace follow::policies {

class PersonFrames {
 public:
  PersonFrames()
      : robot_(sim::load_robot_model(FOLLOW_DEFAULT_URDF)),
        world_(scenario::load_world(FOLLOW_SCENARIOS_WORLDS "/training_room.world")),
        renderer_(sim::make_osmesa_renderer(world_, sim::render_options(robot_.camera))) {}

  const sim::RobotModel& robot() const { return robot_; }
  const scenario::World& world() const { return world_; }

  /// The rgb8 frame (128 x 128), the person hidden where `visible` is false.
  const std::vector<std::uint8_t>& render(double distance, double bearing, bool visible = true, double phase = 0.3) {
    sim::FrameState s;
    s.X_WC = robot_.camera.X_BC;
    s.X_WH.translation() = Eigen::Vector3d(distance * std::cos(bearing), distance * std::sin(bearing), 0);
    s.X_WH.linear() = Eigen::AngleAxisd(bearing, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.walk_phase = phase;
    s.person_visible = visible;
    s.appearance = sim::default_appearance(world_);
    renderer_->render(s, rgb_);
    return rgb_;
  }

 private:
  sim::RobotModel robot_;
  scenario::World world_;
  std::unique_ptr<sim::Renderer> renderer_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace follow::policies
