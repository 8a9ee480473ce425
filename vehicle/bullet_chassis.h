#pragma once
// The tractor's chassis as a Bullet rigid body (docs/design.md, section 8): 6 DOF, gravity, and the
// collision of its box with the terrain's ground shape, for when something goes wrong (rolling
// over, a deep rut); the tires' forces reach it as one wrench per tick. Bullet's own vehicle and
// wheel contacts are not used, since they cannot produce longitudinal slip.
//
// Frames: scenario W (x east, y north, z up) in double for everything reported; Bullet's frame
// L = W - terrain.origin() (the field's centre), single precision, only inside. Chassis B: x
// forward, y left, z up, origin at the centre of mass. SI units.

#include <Eigen/Core>

#include <array>
#include <memory>

#include "terrain/terrain.h"
#include "terrain/terrain_collision.h"

namespace ft {

/// Bullet's dispatcher, with the chassis–ground narrowphase switched off while the chassis is
/// clearly above the ground. The ground's bounding box spans the whole field's heights, so the
/// chassis overlaps it most of the time; the narrowphase would then test every grid triangle
/// under the chassis on every tick, for a contact that only a roll-over or a deep rut makes.
/// The tractor's world holds only these two objects, so the gate is one flag for every pair.
class ChassisGroundDispatcher : public btCollisionDispatcher {
 public:
  using btCollisionDispatcher::btCollisionDispatcher;
  void setChassisNearGround(bool near) { near_ground_ = near; }
  bool needsCollision(const btCollisionObject* a, const btCollisionObject* b) override {
    return near_ground_ && btCollisionDispatcher::needsCollision(a, b);
  }

 private:
  bool near_ground_ = true;
};

/// The chassis' collision box in B [m] and its friction on the ground.
struct ChassisBox {
  double x_lo_m = -1.0, x_hi_m = 1.0;  ///< rear and front faces [m]
  double y_half_m = 0.4;               ///< half width [m]
  double z_lo_m = -0.3, z_hi_m = 0.7;  ///< underside and top [m]
  double friction = 0.6;               ///< Bullet's Coulomb coefficient on the ground [-]
};

/// Mass properties of the chassis.
struct ChassisMass {
  double mass_kg = 850.0;                                    ///< [kg], > 0
  Eigen::Vector3d inertia_B_kgm2 = Eigen::Vector3d::Ones();  ///< principal, about the COM [kg m^2]
  double gravity_mps2 = 9.81;                                ///< [m/s^2]
};

/// Pose and velocities of the chassis' centre of mass in W, refreshed after every step.
struct ChassisState {
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  ///< [rad/s]
};

class BulletChassis {
 public:
  /// Places the chassis at rest with rotation R_WB and centre of mass p_W. The terrain must
  /// outlive the chassis.
  BulletChassis(const Terrain& terrain, const TerrainCollisionOptions& collision,
                const ChassisBox& box, const ChassisMass& mass, const Eigen::Matrix3d& R_WB,
                const Eigen::Vector3d& p_W);
  ~BulletChassis();
  BulletChassis(const BulletChassis&) = delete;
  BulletChassis& operator=(const BulletChassis&) = delete;

  /// Applies the wrench (force [N], torque about the centre of mass [N m], in W) and advances
  /// Bullet by dt_s.
  void advance(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W, double dt_s);
  const ChassisState& state() const { return state_; }

  /// Steps taken by each route: the world's whole step (collision detection, islands, the
  /// constraint solver) and the free step, the same bits without them, taken while the box is
  /// clear of the ground and holds no contact point.
  struct StepCounts {
    long world = 0;
    long free = 0;
  };
  const StepCounts& stepCounts() const { return steps_; }
  /// With false every tick takes the world's whole step (for the tests that compare the two).
  void setFreeSteps(bool enabled) { free_steps_ = enabled && free_step_valid_; }
  /// Lowest corner of the box's underside above the terrain below it [m] (< 0: in the ground).
  double clearance_m() const;

 private:
  /// Bullet's contact threshold: the narrowphase runs within it of the ground, and more [m].
  static constexpr double kContactGate_m = 0.02;
  /// The fastest fall the narrowphase's gate allows for in one tick [m/s].
  static constexpr double kMaxFallSpeed_mps = 40.0;

  void addBody(const ChassisBox& box, const ChassisMass& mass, const Eigen::Matrix3d& R_WB,
               const Eigen::Vector3d& p_W);
  void readState();
  void warmUp();
  bool nearGround(double dt_s) const;
  bool holdsContact() const;
  void freeStep(btScalar dt);

  const Terrain& terrain_;
  Eigen::Vector3d origin_W_;
  std::array<Eigen::Vector3d, 8> p_B_corner_;  // the bottom four first, then the top four
  // Bullet, in creation order (destroyed in reverse).
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<ChassisGroundDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  std::unique_ptr<TerrainCollision> ground_;
  std::unique_ptr<btConvexHullShape> shape_;
  std::unique_ptr<btRigidBody> body_;
  ChassisState state_;
  StepCounts steps_;
  bool free_step_valid_ = false;  // the body is one that the free step integrates as Bullet does
  bool free_steps_ = false;
};

}  // namespace ft
