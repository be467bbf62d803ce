#include "follow_scenario/world.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include <sdf/Actor.hh>
#include <sdf/Box.hh>
#include <sdf/Collision.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Element.hh>
#include <sdf/Geometry.hh>
#include <sdf/Light.hh>
#include <sdf/Link.hh>
#include <sdf/Material.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Plane.hh>
#include <sdf/Root.hh>
#include <sdf/Visual.hh>
#include <sdf/World.hh>

namespace follow::scenario {
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d to_eigen(const ignition::math::Pose3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  X.linear() = Eigen::Quaterniond(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z()).toRotationMatrix();
  return X;
}

Colour to_colour(const ignition::math::Color& c) { return {c.R(), c.G(), c.B(), c.A()}; }

std::string where(const sdf::ElementPtr& e, const std::string& file) {
  std::string out = file;
  if (e && e->LineNumber()) out += ":" + std::to_string(*e->LineNumber());
  return out;
}

std::vector<std::string> resource_dirs() {
  std::vector<std::string> dirs;
  for (const char* var : {"SDF_PATH", "GZ_SIM_RESOURCE_PATH", "IGN_GAZEBO_RESOURCE_PATH", "GAZEBO_MODEL_PATH"}) {
    const char* v = std::getenv(var);
    if (v == nullptr) continue;
    std::stringstream s(v);
    std::string dir;
    while (std::getline(s, dir, ':'))
      if (!dir.empty()) dirs.push_back(dir);
  }
  return dirs;
}

// model://NAME[/rest] -> a directory holding NAME: the user's resource paths first, then
// the built-in models; "" when not found (libsdformat then reports the include).
std::string find_model(const std::string& uri) {
  const std::string scheme = "model://";
  if (uri.rfind(scheme, 0) != 0) return {};
  const std::string rest = uri.substr(scheme.size());
  for (const auto& dir : resource_dirs()) {
    if (fs::exists(fs::path(dir) / rest)) return (fs::path(dir) / rest).string();
  }
  for (const char* dir : {FOLLOW_BUILTIN_MODELS_INSTALL, FOLLOW_BUILTIN_MODELS_SOURCE}) {
    if (fs::exists(fs::path(dir) / rest)) return (fs::path(dir) / rest).string();
  }
  return {};
}

// X_WP: the pose of the frame the model's pose is given in (the world, or a parent model).
void add_model_solids(const sdf::Model& model, const Eigen::Isometry3d& X_WP, const std::string& file,
                      World& world) {
  ignition::math::Pose3d model_pose;
  const sdf::Errors model_errors = model.SemanticPose().Resolve(model_pose);
  if (!model_errors.empty())
    throw ScenarioError(where(model.Element(), file) + ": model '" + model.Name() +
                        "': cannot place it: " + model_errors.front().Message());
  const Eigen::Isometry3d X_WM = X_WP * to_eigen(model_pose);
  for (uint64_t m = 0; m < model.ModelCount(); ++m) add_model_solids(*model.ModelByIndex(m), X_WM, file, world);
  for (uint64_t l = 0; l < model.LinkCount(); ++l) {
    const sdf::Link& link = *model.LinkByIndex(l);
    Colour colour;
    for (uint64_t v = 0; v < link.VisualCount(); ++v) {
      if (const sdf::Material* mat = link.VisualByIndex(v)->Material()) {
        colour = to_colour(mat->Diffuse());
        break;
      }
    }
    for (uint64_t c = 0; c < link.CollisionCount(); ++c) {
      const sdf::Collision& col = *link.CollisionByIndex(c);
      ignition::math::Pose3d pose;
      const sdf::Errors errors = col.SemanticPose().Resolve(pose, "__model__");
      if (!errors.empty())
        throw ScenarioError(where(col.Element(), file) + ": collision '" + col.Name() +
                            "': cannot place it in the world: " + errors.front().Message());
      Solid s;
      s.model = model.Name();
      s.name = model.Name() + "/" + link.Name() + "/" + col.Name();
      s.X_WS = X_WM * to_eigen(pose);
      s.colour = colour;
      const sdf::Geometry& g = *col.Geom();
      switch (g.Type()) {
        case sdf::GeometryType::BOX: {
          const auto& sz = g.BoxShape()->Size();
          s.shape = SolidShape::kBox;
          s.size = {sz.X(), sz.Y(), sz.Z()};
          break;
        }
        case sdf::GeometryType::CYLINDER: {
          const auto* cyl = g.CylinderShape();
          s.shape = SolidShape::kCylinder;
          s.size = {2 * cyl->Radius(), 2 * cyl->Radius(), cyl->Length()};
          break;
        }
        case sdf::GeometryType::PLANE: {
          const auto* plane = g.PlaneShape();
          s.shape = SolidShape::kPlane;
          s.size = {plane->Size().X(), plane->Size().Y(), 0.0};
          break;
        }
        default:
          throw ScenarioError(where(col.Element(), file) + ": collision '" + s.name +
                              "': only box, cylinder and plane geometry are supported");
      }
      s.role = classify_role(s.model, s.shape);
      world.solids.push_back(s);
    }
  }
}

// Waypoints read from the elements, so errors can give their line.
Actor read_actor(const sdf::Actor& a, const std::string& file) {
  Actor actor;
  actor.name = a.Name();
  actor.X_WA = to_eigen(a.RawPose());
  actor.skin = a.SkinFilename();
  for (uint64_t i = 0; i < a.AnimationCount(); ++i) actor.interpolate_x = a.AnimationByIndex(i)->InterpolateX();
  actor.script.loop = a.ScriptLoop();
  actor.script.delay_start = a.ScriptDelayStart();
  actor.script.auto_start = a.ScriptAutoStart();
  const sdf::ElementPtr root = a.Element();
  const std::string actor_where = "actor '" + actor.name + "'";
  if (!root->HasElement("script"))
    throw ScenarioError(where(root, file) + ": " + actor_where + ": has no <script> with a trajectory");
  const sdf::ElementPtr script = root->GetElement("script");
  for (sdf::ElementPtr t = script->GetFirstElement(); t; t = t->GetNextElement()) {
    if (t->GetName() != "trajectory") continue;
    Trajectory traj;
    traj.id = t->Get<int>("id");
    traj.type = t->Get<std::string>("type");
    traj.tension = t->Get<double>("tension");
    for (sdf::ElementPtr w = t->GetFirstElement(); w; w = w->GetNextElement()) {
      if (w->GetName() != "waypoint") continue;
      Waypoint wp;
      wp.time = w->Get<double>("time");
      wp.X_WA = to_eigen(w->Get<ignition::math::Pose3d>("pose"));
      if (!traj.waypoints.empty() && !(wp.time > traj.waypoints.back().time))
        throw ScenarioError(where(w, file) + ": " + actor_where + ", trajectory " + std::to_string(traj.id) +
                            ": waypoint time " + std::to_string(wp.time) + " does not increase (previous " +
                            std::to_string(traj.waypoints.back().time) + ")");
      if (wp.time < 0)
        throw ScenarioError(where(w, file) + ": " + actor_where + ": waypoint time " + std::to_string(wp.time) +
                            " is negative");
      traj.waypoints.push_back(wp);
    }
    if (traj.waypoints.size() < 2)
      throw ScenarioError(where(t, file) + ": " + actor_where + ", trajectory " + std::to_string(traj.id) +
                          ": needs at least two waypoints");
    if (!(traj.tension >= 0.0 && traj.tension <= 1.0))
      throw ScenarioError(where(t, file) + ": " + actor_where + ": trajectory tension " +
                          std::to_string(traj.tension) + " is outside [0, 1]");
    actor.script.trajectories.push_back(traj);
  }
  if (actor.script.trajectories.empty())
    throw ScenarioError(where(script, file) + ": " + actor_where + ": <script> has no <trajectory>");
  std::stable_sort(actor.script.trajectories.begin(), actor.script.trajectories.end(),
                   [](const Trajectory& x, const Trajectory& y) { return x.id < y.id; });
  if (actor.script.delay_start < 0)
    throw ScenarioError(where(script, file) + ": " + actor_where + ": delay_start " +
                        std::to_string(actor.script.delay_start) + " is negative");
  return actor;
}

}  // namespace

const char* to_string(SolidRole role) {
  switch (role) {
    case SolidRole::kFloor: return "floor";
    case SolidRole::kWall: return "wall";
    case SolidRole::kObstacle: return "obstacle";
  }
  return "unknown";
}

double ActorScript::duration() const {
  double d = 0.0;
  for (const auto& t : trajectories) d += t.duration();
  return d;
}

bool World::has_floor() const {
  return std::any_of(solids.begin(), solids.end(), [](const Solid& s) { return s.role == SolidRole::kFloor; });
}

const Actor& World::actor(const std::string& actor_name) const {
  if (actor_name.empty()) {
    if (actors.size() == 1) return actors.front();
    throw ScenarioError(file + ": world '" + name + "' has " + std::to_string(actors.size()) +
                        " actors; name the one to follow");
  }
  for (const auto& a : actors)
    if (a.name == actor_name) return a;
  throw ScenarioError(file + ": world '" + name + "' has no actor named '" + actor_name + "'");
}

Eigen::Vector4d World::extent_xy() const {
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector4d e(inf, inf, -inf, -inf);
  for (const auto& s : solids) {
    if (s.role == SolidRole::kFloor) continue;
    for (int cx = -1; cx <= 1; cx += 2)
      for (int cy = -1; cy <= 1; cy += 2) {
        const Eigen::Vector3d corner = s.X_WS * Eigen::Vector3d(cx * s.size.x() / 2, cy * s.size.y() / 2, 0);
        e[0] = std::min(e[0], corner.x());
        e[1] = std::min(e[1], corner.y());
        e[2] = std::max(e[2], corner.x());
        e[3] = std::max(e[3], corner.y());
      }
  }
  if (!(e[0] < inf)) e = {-5, -5, 5, 5};
  return e;
}

SolidRole classify_role(const std::string& model_name, SolidShape shape) {
  if (shape == SolidShape::kPlane || model_name == "ground_plane" || model_name.rfind("floor", 0) == 0)
    return SolidRole::kFloor;
  if (model_name.rfind("wall", 0) == 0) return SolidRole::kWall;
  return SolidRole::kObstacle;
}

World load_world(const std::string& path) {
  if (!fs::exists(path)) throw ScenarioError(path + ": world file does not exist");
  sdf::ParserConfig config;
  config.SetFindCallback(find_model);
  sdf::Root root;
  const sdf::Errors errors = root.Load(path, config);
  if (!errors.empty()) {
    const sdf::Error& e = errors.front();
    std::string at = e.FilePath() ? *e.FilePath() : path;
    if (e.LineNumber()) at += ":" + std::to_string(*e.LineNumber());
    std::string message = e.Message();
    std::replace(message.begin(), message.end(), '\n', ' ');
    throw ScenarioError(at + ": " + message);
  }
  if (root.WorldCount() != 1)
    throw ScenarioError(path + ": expected exactly one <world>, found " + std::to_string(root.WorldCount()));
  const sdf::World& w = *root.WorldByIndex(0);
  World world;
  world.file = path;
  world.name = w.Name();
  for (uint64_t i = 0; i < w.ModelCount(); ++i) {
    const sdf::Model& m = *w.ModelByIndex(i);
    if (!m.Static()) continue;  // the workspace's worlds are static but for the actor
    add_model_solids(m, Eigen::Isometry3d::Identity(), path, world);
  }
  for (uint64_t i = 0; i < w.LightCount(); ++i) {
    const sdf::Light& l = *w.LightByIndex(i);
    Light light;
    light.name = l.Name();
    light.directional = l.Type() == sdf::LightType::DIRECTIONAL;
    light.direction = {l.Direction().X(), l.Direction().Y(), l.Direction().Z()};
    light.position = to_eigen(l.RawPose()).translation();
    light.diffuse = to_colour(l.Diffuse());
    light.intensity = l.Intensity();
    world.lights.push_back(light);
  }
  for (uint64_t i = 0; i < w.ActorCount(); ++i) world.actors.push_back(read_actor(*w.ActorByIndex(i), path));
  return world;
}

void validate_world(const World& world) {
  if (!world.has_floor())
    throw ScenarioError(world.file + ": world '" + world.name +
                        "' has no floor (a ground plane, or a static model named floor*)");
  if (world.actors.empty())
    throw ScenarioError(world.file + ": world '" + world.name + "' has no <actor> to follow");
}

}  // namespace follow::scenario
