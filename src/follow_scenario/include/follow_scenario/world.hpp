#pragma once
// A Gazebo SDF world as the workspace sees it: static solids (floor, walls, obstacles)
// with colours, lights, and actors with their waypoint scripts. Loaded once, then
// immutable; every consumer (physics, renderer, actor, maps) reads the same model.
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

namespace follow::scenario {

/// Bad input in a world or scenario file; what() is one line: "FILE[:LINE]: where: what".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Colour {
  double r = 0.7, g = 0.7, b = 0.7, a = 1.0;
};

enum class SolidRole { kFloor, kWall, kObstacle };
enum class SolidShape { kBox, kCylinder, kPlane };
const char* to_string(SolidRole role);

/// One collision geometry of a static model, in the world frame.
struct Solid {
  std::string model;       ///< model name (roles come from it: see classify_role)
  std::string name;        ///< model/link/collision
  SolidRole role = SolidRole::kObstacle;
  SolidShape shape = SolidShape::kBox;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  ///< pose of the shape's centre
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: x y z; cylinder: 2r 2r length; plane: x y 0
  Colour colour;
};

struct Light {
  std::string name;
  bool directional = true;
  Eigen::Vector3d direction{-0.5, 0.1, -0.9};  ///< world frame, for directional lights
  Eigen::Vector3d position{0, 0, 10};
  Colour diffuse{0.8, 0.8, 0.8, 1.0};
  double intensity = 1.0;
};

struct Waypoint {
  double time = 0.0;                                       ///< s from the trajectory's start
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();  ///< actor pose, world frame
};

struct Trajectory {
  int id = 0;
  std::string type = "walking";
  double tension = 0.0;  ///< 0: Catmull-Rom through the waypoints; 1: straight segments
  std::vector<Waypoint> waypoints;
  double duration() const { return waypoints.empty() ? 0.0 : waypoints.back().time; }
};

/// Gazebo's <script>: trajectories play one after the other, in id order.
struct ActorScript {
  bool loop = true;
  double delay_start = 0.0;
  bool auto_start = true;
  std::vector<Trajectory> trajectories;
  double duration() const;
};

struct Actor {
  std::string name;
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  std::string skin;
  bool interpolate_x = true;
  ActorScript script;
};

struct World {
  std::string file;
  std::string name;
  std::vector<Solid> solids;
  std::vector<Light> lights;
  std::vector<Actor> actors;

  bool has_floor() const;
  /// The actor named `name`, or the only one when `name` is empty; throws ScenarioError.
  const Actor& actor(const std::string& actor_name = {}) const;
  /// Axis-aligned extent of the non-floor solids in x, y: min_x, min_y, max_x, max_y.
  Eigen::Vector4d extent_xy() const;
};

/// The role of a static model by name: ground planes and "floor*" are floor, "wall*"
/// walls, anything else an obstacle.
SolidRole classify_role(const std::string& model_name, SolidShape shape);

/// Loads an SDF world file with libsdformat. model://ground_plane and model://sun resolve
/// to built-in models; any other include must be found on SDF_PATH / GZ_SIM_RESOURCE_PATH,
/// else it is an error. Throws ScenarioError naming the file, the element and the problem.
World load_world(const std::string& path);

/// Checks what the workspace needs of a world (a floor; one actor with an increasing,
/// non-empty script); throws ScenarioError.
void validate_world(const World& world);

}  // namespace follow::scenario
