#include "sim_bridge/robot_model.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace follow::sim {
namespace {

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return X;
}

// Pose of `link` in the root link's frame, up the chain of parent joints.
Eigen::Isometry3d pose_in_root(const urdf::ModelInterface& m, const std::string& link, const std::string& file) {
  auto l = m.getLink(link);
  if (!l) throw RobotModelError(file + ": no link named '" + link + "'");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  while (l->parent_joint) {
    X = to_eigen(l->parent_joint->parent_to_joint_origin_transform) * X;
    l = m.getLink(l->parent_joint->parent_link_name);
  }
  return X;
}

double positive(const tinyxml2::XMLElement* parent, const char* name, double fallback, const std::string& where) {
  const tinyxml2::XMLElement* e = parent ? parent->FirstChildElement(name) : nullptr;
  if (e == nullptr) return fallback;
  double v = 0;
  if (e->QueryDoubleText(&v) != tinyxml2::XML_SUCCESS || !(v > 0) || !std::isfinite(v))
    throw RobotModelError(where + ":" + std::to_string(e->GetLineNum()) + ": <" + name + "> must be a positive number");
  return v;
}

}  // namespace

double CameraModel::vertical_fov() const {
  return 2.0 * std::atan(std::tan(horizontal_fov / 2.0) * static_cast<double>(height) / width);
}

RobotModel load_robot_model(const std::string& path) {
  if (!std::filesystem::exists(path)) throw RobotModelError(path + ": robot description does not exist");
  // urdfdom prints its own diagnostics and returns null on failure.
  const urdf::ModelInterfaceSharedPtr m = urdf::parseURDFFile(path);
  if (!m) throw RobotModelError(path + ": not a valid URDF (urdfdom could not parse it)");
  RobotModel r;
  r.name = m->getName();

  auto base = m->getLink("base_link");
  if (!base || !base->collision || !base->collision->geometry ||
      base->collision->geometry->type != urdf::Geometry::CYLINDER)
    throw RobotModelError(path + ": link 'base_link' needs a cylinder <collision>: it is the robot's footprint");
  const auto& cyl = static_cast<const urdf::Cylinder&>(*base->collision->geometry);
  r.footprint_radius = cyl.radius;
  r.base_height = cyl.length;

  auto left = m->getJoint("wheel_left_joint");
  auto right = m->getJoint("wheel_right_joint");
  if (!left || !right || !left->limits || !right->limits)
    throw RobotModelError(path + ": needs joints 'wheel_left_joint' and 'wheel_right_joint' with <limit velocity>");
  auto wheel = m->getLink("wheel_left_link");
  if (!wheel || !wheel->visual || !wheel->visual->geometry || wheel->visual->geometry->type != urdf::Geometry::CYLINDER)
    throw RobotModelError(path + ": link 'wheel_left_link' needs a cylinder <visual> giving the wheel radius");
  r.wheel_radius = static_cast<const urdf::Cylinder&>(*wheel->visual->geometry).radius;
  r.wheel_separation = std::abs(left->parent_to_joint_origin_transform.position.y -
                                right->parent_to_joint_origin_transform.position.y);
  r.max_wheel_speed = std::min(left->limits->velocity, right->limits->velocity);
  if (!(r.wheel_radius > 0 && r.wheel_separation > 0 && r.max_wheel_speed > 0 && r.footprint_radius > 0))
    throw RobotModelError(path + ": wheel radius, wheel separation, wheel velocity limit and footprint radius must be > 0");

  r.camera.X_BC = pose_in_root(*m, r.camera.frame, path);
  if (m->getRoot()->name != "base_footprint")
    throw RobotModelError(path + ": the root link must be 'base_footprint' (the robot's frame on the floor)");

  // The image: the <gazebo reference=...> camera block, as Gazebo reads it.
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw RobotModelError(path + ": " + doc.ErrorStr());
  const tinyxml2::XMLElement* camera = nullptr;
  for (auto* g = doc.RootElement()->FirstChildElement("gazebo"); g && !camera; g = g->NextSiblingElement("gazebo"))
    for (auto* s = g->FirstChildElement("sensor"); s && !camera; s = s->NextSiblingElement("sensor"))
      if (s->Attribute("type", "camera")) camera = s->FirstChildElement("camera");
  if (camera == nullptr)
    throw RobotModelError(path + ": no <gazebo><sensor type=\"camera\"><camera> block for the head camera");
  r.camera.horizontal_fov = positive(camera, "horizontal_fov", r.camera.horizontal_fov, path);
  if (r.camera.horizontal_fov >= M_PI)
    throw RobotModelError(path + ": <horizontal_fov> must be below pi rad");
  const auto* image = camera->FirstChildElement("image");
  r.camera.width = static_cast<int>(positive(image, "width", r.camera.width, path));
  r.camera.height = static_cast<int>(positive(image, "height", r.camera.height, path));
  const auto* clip = camera->FirstChildElement("clip");
  r.camera.near_clip = positive(clip, "near", r.camera.near_clip, path);
  r.camera.far_clip = positive(clip, "far", r.camera.far_clip, path);
  return r;
}

Eigen::Vector2d clamp_twist(const RobotModel& robot, double v, double w) {
  const double half = robot.wheel_separation / 2.0;
  const double left = v - w * half, right = v + w * half;
  const double limit = robot.max_linear_speed();
  const double worst = std::max(std::abs(left), std::abs(right));
  const double k = worst > limit ? limit / worst : 1.0;
  return {k * v, k * w};
}

}  // namespace follow::sim
