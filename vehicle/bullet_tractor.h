#pragma once
// The physical tractor (docs/design.md, section 8), as a set of subsystems: a Bullet rigid-body
// chassis over the terrain's height field (bullet_chassis.h), the actuation (actuation.h), the
// oscillating front axle (front_axle_pivot.h), one tire contact per wheel (tire_contact.h) with its
// spin and slip (wheel.h), the drive line (driveline.h), the implement's draft (implement.h) and
// the sensor suite (sensor_suite.h). This class supplies the numbers and the order: one physics
// tick synchronizes every subsystem at t (actuators -> front axle -> tire contacts -> drive-line
// split
// -> the wrench on the chassis), then advances the chassis by dt and gathers the interval
// statistics of the truth.
//
// Frames: scenario W (x east, y north, z up) in double for everything the plant reports. Vehicle
// frame B: x forward, y left, z up, origin at the centre of mass. Wheels in the order FL, FR, RL,
// RR. Pose of the state x: the rear-axle centre (hub line), heading of x_B, realized
// bicycle-equivalent steering angle. SI units.

#include <array>
#include <cstdint>
#include <memory>

#include "engine/interfaces.h"
#include "vehicle/actuation.h"
#include "vehicle/bullet_chassis.h"
#include "vehicle/driveline.h"
#include "vehicle/front_axle_pivot.h"
#include "vehicle/implement.h"
#include "vehicle/sensor_suite.h"
#include "vehicle/tire_contact.h"
#include "vehicle/tractor_geometry.h"
#include "vehicle/tractor_params.h"
#include "vehicle/wheel.h"

namespace ft {

/// Kinetic, potential and stored spring energy of the tractor [J].
struct TractorEnergy {
  double kinetic_j = 0.0;    ///< chassis translation and rotation, wheel spin
  double potential_j = 0.0;  ///< m g z of the centre of mass
  double spring_j = 0.0;     ///< tire springs and bump stops
  double total() const { return kinetic_j + potential_j + spring_j; }
};

class BulletTractor final : public Plant {
 public:
  /// Places the tractor at rest on the terrain with its rear-axle centre at (x0.x, x0.y), heading
  /// x0.beta, steering x0.delta, the chassis aligned with the ground normal. The terrain must
  /// outlive the plant. Throws std::invalid_argument naming a bad option.
  BulletTractor(const TractorOptions& options, const Terrain& terrain, const StateVec& x0,
                std::uint64_t seed);
  BulletTractor(const BulletTractor&) = delete;
  BulletTractor& operator=(const BulletTractor&) = delete;

  void actuate(const Command& cmd) override {
    actuation_.tick(cmd, rearWheelSpeed_mps());
    implement_raised_ = cmd.implement_raised;
  }
  void step(double dt_s) override;
  Measurement sample() override;
  Truth truth() const override { return truth_; }
  double time_s() const override { return t_s_; }

  /// Puts the drive in neutral (no torque; the brake still works) or engages it again.
  void setDriveEngaged(bool engaged) { actuation_.setDriveEngaged(engaged); }

  // Diagnostics, for tests and the benchmark.
  TractorEnergy energy() const;
  const WheelState& wheel(int i) const { return wheels_[i]; }
  double normalLoad_n(int i) const { return load_n_[i]; }
  /// Rear-axle centre in W [m].
  Eigen::Vector3d rearAxleCentre_W() const;
  Eigen::Vector3d velocity_W() const { return chassis_->state().v_W; }
  Eigen::Vector3d angularVelocity_W() const { return chassis_->state().w_W; }
  Eigen::Matrix3d rotation_WB() const { return chassis_->state().R_WB; }
  double steeringAngle_rad() const { return actuation_.steeringAngle_rad(); }
  double frontPivot_rad() const { return pivot_.angle_rad(); }
  /// Lowest corner of the chassis box above the terrain below it [m] (< 0: inside the ground).
  double chassisClearance_m() const { return chassis_->clearance_m(); }
  /// The IMU's mounting point in W [m].
  Eigen::Vector3d imuMount_W() const;
  /// Static rolling radius of the rear wheels, the wheel-speed sensor's [m].
  double sensorRollingRadius_m() const { return geometry_.sensor_radius_m; }

 private:
  /// Force [N] and torque about the centre of mass [N m] on the chassis, in W.
  struct Wrench {
    Eigen::Vector3d force_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d torque_W = Eigen::Vector3d::Zero();
  };

  /// Every subsystem at t: the wrench they put on the chassis over the next dt_s.
  Wrench synchronize(double dt_s);
  /// The chassis by dt_s under the wrench, then the truth's interval statistics.
  void advance(const Wrench& wrench, double dt_s);
  /// The four tire contacts (into contact_) for the chassis as it is, the front axle settled.
  /// Returns the front axle's pivot in W [m].
  Eigen::Vector3d contacts(double dt_s);
  /// The wrench of the tires' forces for the spins omega_plus, through the front axle's pivot.
  Wrench tireWrench(const std::array<double, 4>& omega_plus, const Eigen::Vector3d& pivot_W);
  /// Rear wheel speed as the wheel-speed sensor sees it [m/s].
  double rearWheelSpeed_mps() const;
  void accumulate(double dt_s);

  TractorOptions options_;
  const Terrain& terrain_;
  TractorGeometry geometry_;
  std::array<TireContact, 4> tires_;
  std::array<double, kSoilTypes> tan_phi_{};
  std::unique_ptr<BulletChassis> chassis_;
  Actuation actuation_;
  FrontAxlePivot pivot_;
  Driveline driveline_;
  Implement implement_;
  SensorSuite sensors_;
  ImuSensor imu_;

  std::array<WheelState, 4> wheels_{};
  // Workspace of one tick, kept between ticks only so that it is not built anew on every tick.
  std::array<TireContactState, 4> contact_;
  std::array<WheelStep, 4> steps_;
  std::array<double, 4> load_n_{}, deflection_m_{};

  double t_s_ = 0.0;
  bool implement_raised_ = false;  // the command in force lifts the implement (no draft)
  // Interval statistics since the last sample.
  double int_t_ = 0.0, int_along_m_ = 0.0, int_wheel_m_ = 0.0, int_delta_ = 0.0;
  double last_sample_t_s_ = 0.0, last_delta_rad_ = 0.0, last_heading_rad_ = 0.0;
  // The IMU's integrals since the last sample: angle increment in B [rad], velocity increment
  // less gravity in B [m/s]; and the mounting point's velocity at the last tick [m/s].
  Eigen::Vector3d int_gyro_B_ = Eigen::Vector3d::Zero(), int_force_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_v_imu_W_ = Eigen::Vector3d::Zero();
  Truth truth_;
};

}  // namespace ft
