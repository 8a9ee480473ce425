#pragma once
// The physical tractor (DESIGN.md section 6): a Bullet rigid-body chassis over the terrain's
// height field, with our own tire–soil forces, wheel spin, pivoting front axle, open rear
// differential, drive line, implement draft, actuators and sensors. Bullet carries the chassis (6
// DOF, gravity, collisions of the chassis box with the ground); its vehicle and wheel contacts are
// not used, since they cannot produce longitudinal slip.
//
// One physics tick: actuators (the PID on 5 ms ticks) -> steering linkage -> front-axle pivot ->
// per-wheel contact envelope, tire spring, slip and spin (implicit) -> drive-line torque split ->
// wrench on the chassis -> Bullet step -> interval statistics of the truth.
//
// Frames: scenario W (x east, y north, z up) in double for everything the plant reports; Bullet's
// frame L = W - terrain.origin() (the field's centre), single precision, only inside. Vehicle frame
// B: x forward, y left, z up, origin at the centre of mass. Wheels in the order FL, FR, RL, RR.
// Pose of the state x: the rear-axle centre (hub line), heading of x_B, realized bicycle-equivalent
// steering angle.

#include <array>
#include <cstdint>
#include <memory>

#include "engine/interfaces.h"
#include "engine/random.h"
#include "terrain/terrain_collision.h"
#include "vehicle/actuators.h"
#include "vehicle/gps_sensor.h"
#include "vehicle/tractor_params.h"
#include "vehicle/wheel.h"

namespace ft {

enum WheelIndex : int { kFL = 0, kFR = 1, kRL = 2, kRR = 3 };

/// Kinetic, potential and stored spring energy of the tractor [J].
struct TractorEnergy {
  double kinetic_j = 0.0;    ///< chassis translation and rotation, wheel spin
  double potential_j = 0.0;  ///< m g z of the centre of mass
  double spring_j = 0.0;     ///< tire springs and bump stops
  double total() const { return kinetic_j + potential_j + spring_j; }
};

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

class BulletTractor final : public Plant {
 public:
  /// Places the tractor at rest on the terrain with its rear-axle centre at (x0.x, x0.y), heading
  /// x0.beta, steering x0.delta, the chassis aligned with the ground normal. The terrain must
  /// outlive the plant. Throws std::invalid_argument naming a bad option.
  BulletTractor(const TractorOptions& options, const Terrain& terrain, const StateVec& x0,
                std::uint64_t seed);
  ~BulletTractor() override;
  BulletTractor(const BulletTractor&) = delete;
  BulletTractor& operator=(const BulletTractor&) = delete;

  void actuate(const Command& cmd) override;
  void step(double dt_s) override;
  Measurement sample() override;
  Truth truth() const override { return truth_; }
  double time_s() const override { return t_s_; }

  /// Puts the drive in neutral (no torque; the brake still works) or engages it again.
  void setDriveEngaged(bool engaged) { speed_actuator_.setEngaged(engaged); }

  // Diagnostics, for tests and the benchmark.
  TractorEnergy energy() const;
  const WheelState& wheel(int i) const { return wheels_[i]; }
  double normalLoad_n(int i) const { return load_n_[i]; }
  /// Rear-axle centre in W [m].
  Eigen::Vector3d rearAxleCentre_W() const;
  Eigen::Vector3d velocity_W() const { return v_W_; }
  Eigen::Vector3d angularVelocity_W() const { return w_W_; }
  Eigen::Matrix3d rotation_WB() const { return R_WB_; }
  double steeringAngle_rad() const { return steering_.angle_rad(); }
  double frontPivot_rad() const { return pivot_rad_; }
  /// Lowest corner of the chassis box above the terrain below it [m] (< 0: inside the ground).
  double chassisClearance_m() const;
  /// Static rolling radius of the rear wheels, the wheel-speed sensor's [m].
  double sensorRollingRadius_m() const { return sensor_radius_m_; }

 private:
  void readChassis();
  void warmUpBullet();
  bool chassisNearGround(double dt_s) const;
  void accumulate(double dt_s);

  TractorOptions options_;
  const Terrain& terrain_;
  Eigen::Vector3d origin_W_;
  // Bullet, in creation order (destroyed in reverse).
  std::unique_ptr<btDefaultCollisionConfiguration> bt_config_;
  std::unique_ptr<ChassisGroundDispatcher> bt_dispatcher_;
  std::unique_ptr<btDbvtBroadphase> bt_broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> bt_solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> bt_world_;
  std::unique_ptr<TerrainCollision> ground_;
  std::unique_ptr<btConvexHullShape> chassis_shape_;
  std::unique_ptr<btRigidBody> body_;

  // Geometry in B (origin at the centre of mass).
  std::array<Eigen::Vector3d, 4> p_B_hub_;  // front entries: offset from the pivot at zero angle
  Eigen::Vector3d p_B_pivot_, p_B_rear_axle_, p_B_antenna_, p_B_hitch_;
  std::array<Eigen::Vector3d, 8> p_B_box_corner_;  // the bottom four first, then the top four
  std::array<const TireOptions*, 4> tire_;
  std::array<ContactArc, 4> arcs_;
  std::array<double, 4> nominal_load_n_;
  Eigen::Vector3d inertia_B_;
  double sensor_radius_m_ = 0.0;
  std::array<double, kSoilTypes> tan_phi_{};

  // Chassis state cache (W, double), refreshed after every Bullet step.
  Eigen::Matrix3d R_WB_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_W_ = Eigen::Vector3d::Zero(), v_W_ = Eigen::Vector3d::Zero(),
                  w_W_ = Eigen::Vector3d::Zero();

  std::array<WheelState, 4> wheels_{};
  std::array<double, 4> load_n_{}, deflection_m_{};
  double pivot_rad_ = 0.0;
  double pivot_rate_ = 0.0;  // one-step difference, for the tire dampers
  WheelSpeedActuator speed_actuator_;
  SteeringServo steering_;
  long actuation_tick_ = 0;

  double t_s_ = 0.0;
  // Interval statistics since the last sample.
  double int_t_ = 0.0, int_along_m_ = 0.0, int_wheel_m_ = 0.0, int_delta_ = 0.0;
  double last_sample_t_s_ = 0.0, last_delta_rad_ = 0.0, last_heading_rad_ = 0.0;

  GpsSensor gps_;
  RandomStream steer_rng_, wheel_rng_, rate_rng_;
  ScalarSensorFault steer_fault_, wheel_fault_, rate_fault_;
  Truth truth_;
};

}  // namespace ft
