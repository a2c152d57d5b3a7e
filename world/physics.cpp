#include "world/physics.hpp"

#include <btBulletDynamicsCommon.h>

namespace cslens::world {

std::vector<ToolPart> tool_parts(const ToolSpec& t) {
  std::vector<ToolPart> parts;
  const double hw = t.handle_half_width;
  parts.push_back({{t.handle_length / 2, hw, hw}, {t.handle_length / 2, 0, 0}});
  if (t.has_head)
    parts.push_back({{t.head_half_thickness, t.head_half_width, t.head_half_height},
                     {t.handle_length - t.head_half_thickness, 0, -t.head_drop}});
  return parts;
}

namespace {
btTransform to_bt(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     btVector3(T.translation().x(), T.translation().y(), T.translation().z()));
}
}  // namespace

struct Physics::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btCompoundShape> tool_shape;
  std::vector<std::unique_ptr<btDefaultMotionState>> states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  btRigidBody* object = nullptr;
  btRigidBody* tool = nullptr;

  btRigidBody* add(btCollisionShape* shape, double mass, const btTransform& T) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(btScalar(mass), inertia);
    states.push_back(std::make_unique<btDefaultMotionState>(T));
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(mass), states.back().get(), shape, inertia);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(bodies.back().get());
    return bodies.back().get();
  }
  ~Impl() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }
};

Physics::Physics(const WorldConfig& c, const ToolSpec& tool, const ObjectSpec& obj,
                 const Eigen::Isometry3d& grip0, const Eigen::Vector3d& object_start)
    : impl_(std::make_unique<Impl>()), rate_(c.rate_hz) {
  auto& w = impl_->world;
  w.setGravity(btVector3(0, 0, btScalar(-c.gravity)));

  // Table: a static slab whose top face is at table_height.
  const double slab = 0.05;
  impl_->shapes.push_back(std::make_unique<btBoxShape>(btVector3(1.5, 1.5, slab)));
  btTransform tt = btTransform::getIdentity();
  tt.setOrigin(btVector3(0, 0, btScalar(c.table_height - slab)));
  btRigidBody* table = impl_->add(impl_->shapes.back().get(), 0.0, tt);
  table->setFriction(btScalar(c.table_friction));
  table->setRestitution(btScalar(c.restitution));
  table->setRollingFriction(btScalar(c.rolling_friction));

  // Object: dynamic, resting on the table.
  const Eigen::Vector3d& he = obj.half_extents;
  if (obj.shape == ObjectShape::Box)
    impl_->shapes.push_back(std::make_unique<btBoxShape>(btVector3(he.x(), he.y(), he.z())));
  else if (obj.shape == ObjectShape::Cylinder)
    impl_->shapes.push_back(std::make_unique<btCylinderShapeZ>(btVector3(he.x(), he.y(), he.z())));
  else
    impl_->shapes.push_back(std::make_unique<btSphereShape>(btScalar(he.x())));
  btTransform ot = btTransform::getIdentity();
  ot.setOrigin(btVector3(object_start.x(), object_start.y(), object_start.z()));
  impl_->object = impl_->add(impl_->shapes.back().get(), obj.mass, ot);
  impl_->object->setFriction(btScalar(obj.friction));
  impl_->object->setRestitution(btScalar(c.restitution));
  impl_->object->setRollingFriction(btScalar(c.rolling_friction));
  impl_->object->setSpinningFriction(btScalar(c.rolling_friction));
  impl_->object->setActivationState(DISABLE_DEACTIVATION);

  // Tool: a kinematic compound, moved through its motion state each step.
  impl_->tool_shape = std::make_unique<btCompoundShape>();
  for (const auto& part : tool_parts(tool)) {
    impl_->shapes.push_back(std::make_unique<btBoxShape>(
        btVector3(part.half_extents.x(), part.half_extents.y(), part.half_extents.z())));
    btTransform pt = btTransform::getIdentity();
    pt.setOrigin(btVector3(part.centre.x(), part.centre.y(), part.centre.z()));
    impl_->tool_shape->addChildShape(pt, impl_->shapes.back().get());
  }
  impl_->tool = impl_->add(impl_->tool_shape.get(), 0.0, to_bt(grip0));
  impl_->tool->setCollisionFlags(impl_->tool->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  impl_->tool->setActivationState(DISABLE_DEACTIVATION);
  impl_->tool->setFriction(btScalar(0.5));
  impl_->tool->setRestitution(btScalar(c.restitution));
}

Physics::~Physics() = default;

void Physics::step(const Eigen::Isometry3d& grip) {
  impl_->tool->getMotionState()->setWorldTransform(to_bt(grip));
  impl_->world.stepSimulation(btScalar(1.0 / rate_), 1, btScalar(1.0 / rate_));
}

Eigen::Isometry3d Physics::object_pose() const {
  const btTransform& T = impl_->object->getWorldTransform();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  btQuaternion q = T.getRotation();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(T.getOrigin().x(), T.getOrigin().y(), T.getOrigin().z());
  return out;
}

}  // namespace cslens::world
