#include "vehicle/bullet_chassis.h"

#include <algorithm>

namespace ft {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}
Eigen::Vector3d fromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

}  // namespace

BulletChassis::BulletChassis(const Terrain& terrain, const TerrainCollisionOptions& collision,
                             const ChassisBox& box, const ChassisMass& mass,
                             const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& p_W)
    : terrain_(terrain), origin_W_(terrain.origin()) {
  for (int k = 0; k < 4; ++k) {
    const double x = k < 2 ? box.x_hi_m : box.x_lo_m, y = (k % 2) ? -box.y_half_m : box.y_half_m;
    p_B_corner_[k] = Eigen::Vector3d(x, y, box.z_lo_m);
    p_B_corner_[k + 4] = Eigen::Vector3d(x, y, box.z_hi_m);
  }
  // The world holds two objects, the chassis and the ground: a few contact manifolds and
  // collision algorithms at a time (the pair's, a height-field triangle's, the warm-up's), not
  // the thousands of Bullet's default pools (4096 of each, some 4 MB, every page of which a new
  // world touches to link its free list). Past a pool's size Bullet falls back to the heap, which
  // loop_allocation_test would catch inside the loop.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 16;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<ChassisGroundDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  world_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                     solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, static_cast<btScalar>(-mass.gravity_mps2)));
  world_->setForceUpdateAllAabbs(false);
  ground_ = std::make_unique<TerrainCollision>(terrain, collision);
  world_->addCollisionObject(ground_->object());
  addBody(box, mass, R_WB, p_W);
  warmUp();
  readState();
}

BulletChassis::~BulletChassis() {
  world_->removeRigidBody(body_.get());
  world_->removeCollisionObject(ground_->object());
}

void BulletChassis::addBody(const ChassisBox& box, const ChassisMass& mass,
                            const Eigen::Matrix3d& R, const Eigen::Vector3d& p_W) {
  // The box, off the centre of mass, as a convex hull of its corners rather than a box inside a
  // compound shape: Bullet builds a compound's collision algorithm on the heap each time the
  // chassis' bounding box starts to overlap the terrain's (on every high bump), while a convex
  // shape's algorithms come from the dispatcher's pools, so the physics loop never allocates. The
  // corners sit one collision margin inside the box, which the margin puts back: the same rounded
  // box a btBoxShape of these extents is.
  shape_ = std::make_unique<btConvexHullShape>();
  const double margin = static_cast<double>(shape_->getMargin());
  const Eigen::Vector3d centre(0.5 * (box.x_hi_m + box.x_lo_m), 0.0,
                               0.5 * (box.z_hi_m + box.z_lo_m));
  const Eigen::Vector3d core_half(0.5 * (box.x_hi_m - box.x_lo_m) - margin, box.y_half_m - margin,
                                  0.5 * (box.z_hi_m - box.z_lo_m) - margin);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    shape_->addPoint(toBt(centre + sign.cwiseProduct(core_half)), k == 7);
  }
  btTransform start;
  start.setIdentity();
  start.setOrigin(toBt(p_W - origin_W_));
  start.setBasis(btMatrix3x3(static_cast<btScalar>(R(0, 0)), static_cast<btScalar>(R(0, 1)),
                             static_cast<btScalar>(R(0, 2)), static_cast<btScalar>(R(1, 0)),
                             static_cast<btScalar>(R(1, 1)), static_cast<btScalar>(R(1, 2)),
                             static_cast<btScalar>(R(2, 0)), static_cast<btScalar>(R(2, 1)),
                             static_cast<btScalar>(R(2, 2))));
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(mass.mass_kg), nullptr,
                                                shape_.get(), toBt(mass.inertia_B_kgm2));
  info.m_startWorldTransform = start;
  info.m_friction = static_cast<btScalar>(box.friction);
  info.m_linearDamping = 0.0f;
  info.m_angularDamping = 0.0f;
  body_ = std::make_unique<btRigidBody>(info);
  body_->setActivationState(DISABLE_DEACTIVATION);  // a sleeping body ignores applied forces
  body_->setSleepingThresholds(0.0f, 0.0f);
  world_->addRigidBody(body_.get());
  // The free step does what the world's step does to this body and no other: no damping, no
  // continuous collision detection, the gyroscopic term only in its implicit body-frame form.
  free_step_valid_ = body_->getFlags() == BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY &&
                     body_->getLinearDamping() == 0.0f && body_->getAngularDamping() == 0.0f &&
                     body_->getCcdMotionThreshold() == 0.0f;
  free_steps_ = free_step_valid_;
}

void BulletChassis::warmUp() {
  // Bullet grows its internal arrays on first use: the island manager's and the solver's, the
  // dispatcher's list of manifolds, the broadphase trees' traversal stacks. Grow them here, with
  // one tiny step whose effect on the body is undone and a manifold taken and given back, so that
  // the physics loop itself never allocates (tests/experiments/loop_allocation_test.cc).
  const btTransform pose = body_->getWorldTransform();
  const btVector3 v = body_->getLinearVelocity();
  const btVector3 w = body_->getAngularVelocity();
  btPersistentManifold* held = dispatcher_->getNewManifold(body_.get(), ground_->object());
  dispatcher_->setChassisNearGround(true);
  world_->stepSimulation(static_cast<btScalar>(1e-6), 0);
  dispatcher_->releaseManifold(held);
  body_->setWorldTransform(pose);
  body_->setInterpolationWorldTransform(pose);
  body_->setLinearVelocity(v);
  body_->setAngularVelocity(w);
  body_->setInterpolationLinearVelocity(v);
  body_->setInterpolationAngularVelocity(w);
  body_->clearForces();
  body_->updateInertiaTensor();
  world_->updateSingleAabb(body_.get());
  btDbvt::ICollide ignore;
  for (int k = 0; k < 2; ++k) {
    btDbvt& tree = broadphase_->m_sets[k];
    tree.collideTTpersistentStack(tree.m_root, broadphase_->m_sets[1 - k].m_root, ignore);
  }
}

void BulletChassis::readState() {
  const btTransform& t = body_->getWorldTransform();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) state_.R_WB(r, c) = b[r][c];
  }
  state_.p_W = fromBt(t.getOrigin()) + origin_W_;
  state_.v_W = fromBt(body_->getLinearVelocity());
  state_.w_W = fromBt(body_->getAngularVelocity());
}

void BulletChassis::advance(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W,
                            double dt_s) {
  body_->applyCentralForce(toBt(force_W));
  body_->applyTorque(toBt(torque_W));
  const bool near = nearGround(dt_s);
  if (free_steps_ && !near && !holdsContact()) {
    freeStep(static_cast<btScalar>(dt_s));
    ++steps_.free;
  } else {
    dispatcher_->setChassisNearGround(near);
    world_->stepSimulation(static_cast<btScalar>(dt_s), 0);
    ++steps_.world;
  }
  readState();
}

bool BulletChassis::holdsContact() const {
  // A manifold keeps its points while the gate is shut, and the solver acts on them. The gate's
  // margin for the fall speed lets the narrowphase drop them before it shuts; this covers a body
  // that leaves the ground faster than that.
  for (int i = 0; i < dispatcher_->getNumManifolds(); ++i) {
    if (dispatcher_->getManifoldByIndexInternal(i)->getNumContacts() > 0) return true;
  }
  return false;
}

void BulletChassis::freeStep(btScalar dt) {
  // btDiscreteDynamicsWorld::stepSimulation(dt, 0) on a lone body with nothing to collide with
  // and no constraint is Bullet's own body integration between the calls below, in this order
  // and with these sums, so the free step leaves the body with the same bits
  // (BulletChassis.TheFreeStepGivesTheBitsOfTheWorldsStep). What it leaves out does not touch the
  // body: the bounding box and the broadphase (updated again on the next whole step), the
  // prediction's pose (used only by continuous collision detection, and overwritten below), the
  // islands, and the solver's set-up and iterations over no constraint.
  btRigidBody& body = *body_;
  body.applyGravity();
  // The world's prediction then damps the velocities, here by zero: a product by pow(1, dt),
  // which is exactly 1, so it is left out.
  // The solver: each body's external impulses and the implicit gyroscopic one, then the
  // write-back of its velocities, to which it first adds the constraints' (zero) deltas.
  const btVector3 no_delta(0.0f, 0.0f, 0.0f);
  const btVector3 force_impulse = body.getTotalForce() * body.getInvMass() * dt;
  btVector3 torque_impulse = body.getTotalTorque() * body.getInvInertiaTensorWorld() * dt;
  torque_impulse += body.computeGyroscopicImpulseImplicit_Body(dt);
  body.setLinearVelocity((body.getLinearVelocity() + no_delta) + force_impulse);
  body.setAngularVelocity((body.getAngularVelocity() + no_delta) + torque_impulse);
  // The integration of the pose, and the end of the step.
  body.setHitFraction(1.0f);
  btTransform next;
  body.predictIntegratedTransform(dt, next);
  body.proceedToTransform(next);
  body.clearForces();
}

bool BulletChassis::nearGround(double dt_s) const {
  // Bullet's narrowphase runs while the box's lowest corner is within the gate of the highest
  // ground under the box (0.06 m at 1 kHz), heights taken above the field's slope, so that the
  // gate is as tight on a slope as on the level; it is taken afresh before every step.
  const double gate_m = kContactGate_m + kMaxFallSpeed_mps * dt_s;
  double z_min = 1e300, x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const Eigen::Vector3d& c : p_B_corner_) {
    const Eigen::Vector3d p = state_.p_W + state_.R_WB * c;
    z_min = std::min(z_min, p.z() - ground_->planeHeight(p.x(), p.y()));
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  return !(z_min - ground_->maxHeightAbovePlaneOver(x_lo, y_lo, x_hi, y_hi) > gate_m);
}

double BulletChassis::clearance_m() const {
  double lowest = 1e300;
  for (int k = 0; k < 4; ++k) {  // the bottom corners
    const Eigen::Vector3d p = state_.p_W + state_.R_WB * p_B_corner_[k];
    lowest = std::min(lowest, p.z() - terrain_.height(p.x(), p.y()));
  }
  return lowest;
}

}  // namespace ft
