#include "sim_bridge/physics.hpp"

#include <btBulletCollisionCommon.h>

#include <cmath>
#include <map>

namespace follow::sim {
namespace {

btTransform to_bt(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
}

// Everything but the robot itself: walls, obstacles, the person.
struct SweepCallback : btCollisionWorld::ClosestConvexResultCallback {
  SweepCallback(const btVector3& from, const btVector3& to) : ClosestConvexResultCallback(from, to) {}
};

struct ContactCollector : btCollisionWorld::ContactResultCallback {
  explicit ContactCollector(double threshold) : threshold_(threshold) {}
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (cp.getDistance() > threshold_) return 0;
    const bool robot_is_a = a->getCollisionObject()->getUserIndex() < 0;
    const btCollisionObject* other = robot_is_a ? b->getCollisionObject() : a->getCollisionObject();
    Hit& h = hits[other->getUserIndex()];
    const double depth = std::max(0.0, -static_cast<double>(cp.getDistance()));
    if (!h.valid || depth > h.depth) {
      const btVector3 p = robot_is_a ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
      const btVector3 n = robot_is_a ? cp.m_normalWorldOnB : -cp.m_normalWorldOnB;
      h = {true, depth, Eigen::Vector3d(p.x(), p.y(), p.z()), Eigen::Vector3d(n.x(), n.y(), n.z())};
    }
    return 0;
  }
  struct Hit {
    bool valid = false;
    double depth = 0;
    Eigen::Vector3d point, normal;
  };
  std::map<int, Hit> hits;  // by user index: ordered, so reports are deterministic
  double threshold_;
};

}  // namespace

Eigen::Isometry3d isometry(const BasePose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  X.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  std::vector<std::pair<std::string, ContactKind>> names;  // by user index
  btCylinderShapeZ* robot_shape = nullptr;
  btCollisionObject robot;
  btCollisionObject* person = nullptr;
  double robot_z = 0.0;
  double person_z = 0.0;

  btCollisionObject* add(std::unique_ptr<btCollisionShape> shape, const btTransform& X, std::string name,
                         ContactKind kind) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    obj->setWorldTransform(X);
    obj->setUserIndex(static_cast<int>(names.size()));
    names.emplace_back(std::move(name), kind);
    world.addCollisionObject(obj.get());
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(obj));
    return objects.back().get();
  }
};

PhysicsWorld::PhysicsWorld(const scenario::World& world, const RobotModel& robot, const PhysicsParams& params)
    : impl_(std::make_unique<Impl>()), robot_(robot), params_(params) {
  for (const auto& s : world.solids) {
    if (s.role == scenario::SolidRole::kFloor) continue;  // the base moves on it, never into it
    const ContactKind kind = s.role == scenario::SolidRole::kWall ? ContactKind::kWall : ContactKind::kObstacle;
    std::unique_ptr<btCollisionShape> shape;
    if (s.shape == scenario::SolidShape::kCylinder)
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.size.x() / 2, s.size.y() / 2, s.size.z() / 2));
    else
      shape = std::make_unique<btBoxShape>(btVector3(s.size.x() / 2, s.size.y() / 2, s.size.z() / 2));
    impl_->add(std::move(shape), to_bt(s.X_WS), s.name, kind);
  }
  impl_->person_z = params_.person_height / 2;
  impl_->person = impl_->add(std::make_unique<btCylinderShapeZ>(btVector3(params_.person_radius, params_.person_radius,
                                                                          params_.person_height / 2)),
                             btTransform(btQuaternion::getIdentity(), btVector3(1e3, 1e3, impl_->person_z)),
                             "person", ContactKind::kPerson);
  // The robot is not in the world: it is swept and tested against it.
  impl_->robot_z = 0.02 + robot_.base_height / 2;
  auto shape = std::make_unique<btCylinderShapeZ>(
      btVector3(robot_.footprint_radius, robot_.footprint_radius, robot_.base_height / 2));
  impl_->robot_shape = shape.get();
  impl_->shapes.push_back(std::move(shape));
  impl_->robot.setCollisionShape(impl_->robot_shape);
  impl_->robot.setUserIndex(-1);
  impl_->world.updateAabbs();
}

PhysicsWorld::~PhysicsWorld() {
  for (auto& o : impl_->objects) impl_->world.removeCollisionObject(o.get());
}

void PhysicsWorld::reset(const BasePose& pose, const Eigen::Vector2d& person_xy) {
  pose_ = pose;
  set_person(person_xy);
}

void PhysicsWorld::set_person(const Eigen::Vector2d& p) {
  impl_->person->setWorldTransform(
      btTransform(btQuaternion::getIdentity(), btVector3(p.x(), p.y(), impl_->person_z)));
  impl_->world.updateSingleAabb(impl_->person);
}

StepResult PhysicsWorld::step(double linear, double angular, double duration) {
  const Eigen::Vector2d twist = clamp_twist(robot_, linear, angular);
  const double v = twist.x(), w = twist.y();
  const BasePose start = pose_;
  const int substeps = std::max(1, static_cast<int>(std::lround(duration / params_.substep)));
  const double dt = duration / substeps;
  auto transform = [&](const BasePose& p) {
    return btTransform(btQuaternion(btVector3(0, 0, 1), p.yaw), btVector3(p.x, p.y, impl_->robot_z));
  };
  std::map<int, ContactEvent> contacts;
  auto record = [&](int index, const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double depth) {
    auto it = contacts.find(index);
    if (it != contacts.end() && it->second.depth >= depth) return;
    ContactEvent c;
    c.other = impl_->names[index].first;
    c.kind = impl_->names[index].second;
    c.point = point;
    c.normal = normal;
    c.depth = depth;
    contacts[index] = c;
  };
  for (int i = 0; i < substeps; ++i) {
    // Exact unicycle motion over the substep.
    BasePose target = pose_;
    if (std::abs(w) > 1e-12) {
      target.x += v / w * (std::sin(pose_.yaw + w * dt) - std::sin(pose_.yaw));
      target.y -= v / w * (std::cos(pose_.yaw + w * dt) - std::cos(pose_.yaw));
    } else {
      target.x += v * dt * std::cos(pose_.yaw);
      target.y += v * dt * std::sin(pose_.yaw);
    }
    target.yaw = pose_.yaw + w * dt;
    const btTransform from = transform(pose_), to = transform(target);
    if ((to.getOrigin() - from.getOrigin()).length2() > 0) {
      SweepCallback sweep(from.getOrigin(), to.getOrigin());
      impl_->world.convexSweepTest(impl_->robot_shape, from, to, sweep);
      if (sweep.hasHit()) {
        // Stop short of what was hit, keeping the skin; the heading still turns (a
        // cylinder turns in place without touching anything new).
        const double travel = (to.getOrigin() - from.getOrigin()).length();
        const double f = std::max(0.0, static_cast<double>(sweep.m_closestHitFraction) - params_.skin / travel);
        target.x = pose_.x + f * (target.x - pose_.x);
        target.y = pose_.y + f * (target.y - pose_.y);
        const btVector3 p = sweep.m_hitPointWorld, n = sweep.m_hitNormalWorld;
        record(sweep.m_hitCollisionObject->getUserIndex(), {p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, 0.0);
      }
    }
    pose_ = target;
    // Overlaps the sweep cannot see: the person walking into the robot, or a start
    // inside something.
    impl_->robot.setWorldTransform(transform(pose_));
    ContactCollector touching(2 * params_.skin);
    impl_->world.contactTest(&impl_->robot, touching);
    for (const auto& [index, h] : touching.hits) record(index, h.point, h.normal, h.depth);
  }
  pose_.yaw = std::remainder(pose_.yaw, 2 * M_PI);
  StepResult r;
  r.pose = pose_;
  // Signed: the displacement along the heading half way through the step.
  const double mid = start.yaw + 0.5 * std::remainder(pose_.yaw - start.yaw, 2 * M_PI);
  r.linear = ((pose_.x - start.x) * std::cos(mid) + (pose_.y - start.y) * std::sin(mid)) / duration;
  r.angular = std::remainder(pose_.yaw - start.yaw, 2 * M_PI) / duration;
  for (auto& [index, c] : contacts) r.contacts.push_back(c);
  return r;
}

}  // namespace follow::sim
