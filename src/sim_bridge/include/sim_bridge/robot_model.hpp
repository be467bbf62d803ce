#pragma once
// What the simulator takes from the robot's URDF: footprint, drive, camera.
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace follow::sim {

class RobotModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CameraModel {
  std::string frame = "head_camera_rgb_optical_frame";
  /// Optical frame (z forward, x right, y down) in the base footprint frame.
  Eigen::Isometry3d X_BC = Eigen::Isometry3d::Identity();
  double horizontal_fov = 1.0123;  ///< rad
  int width = 128;
  int height = 128;
  double near_clip = 0.05;
  double far_clip = 20.0;
  /// Vertical field of view for this image's aspect ratio (square pixels).
  double vertical_fov() const;
};

struct RobotModel {
  std::string name;
  double footprint_radius = 0.27;   ///< m, base_link's collision cylinder
  double base_height = 0.26;        ///< m, its length
  double wheel_radius = 0.0985;     ///< m
  double wheel_separation = 0.4044; ///< m
  double max_wheel_speed = 10.15;   ///< rad/s, the wheel joints' velocity limit
  CameraModel camera;
  double max_linear_speed() const { return wheel_radius * max_wheel_speed; }
};

/// Parses the URDF at `path` (urdfdom for links and joints, its <gazebo> camera block for
/// the image); throws RobotModelError naming the file and what is missing or wrong.
RobotModel load_robot_model(const std::string& path);

/// Clamps a commanded twist to the wheels' limits, scaling both wheels by the same
/// factor so the path's curvature is kept. Returns {v, w}.
Eigen::Vector2d clamp_twist(const RobotModel& robot, double v, double w);

}  // namespace follow::sim
