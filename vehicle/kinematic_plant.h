#pragma once
// A plant that is the paper's kinematic model itself (Eq. 1) with its own true kappa, mu,
// integrated by RK4 at the physics rate, with ideal actuators and the paper's Gaussian sensors
// (Sec. 5): GPS at the antenna, the steering potentiometer, and the realized wheel speed and
// steering rate averaged over the last sample interval. For fast tests of the estimator and the
// controller before (and beside) the physical tractor.

#include <cstdint>

#include "engine/interfaces.h"
#include "engine/random.h"
#include "vehicle/kinematic_model.h"
#include "vehicle/sensor_fault.h"

namespace ft {

/// Gaussian sensors of the paper (Sec. 5), an optional GPS dropout, and faults of the actuation
/// sensors.
struct SimpleSensorOptions {
  bool noise = true;          ///< false: noise-free measurements
  double gps_sigma_m = 0.03;  ///< per axis [m]
  double steer_angle_sigma_rad = 0.01745;
  double wheel_speed_sigma_mps = 0.1;
  double steer_rate_sigma_radps = 0.1;
  double dropout_start_s = -1.0;               ///< GPS invalid from here (negative: never) [s]
  double dropout_duration_s = 0.0;             ///< for this long [s]
  ScalarSensorFaultOptions steer_angle_fault;  ///< potentiometer [rad]
  ScalarSensorFaultOptions wheel_speed_fault;  ///< [m/s]
  ScalarSensorFaultOptions steer_rate_fault;   ///< [rad/s]
};

struct KinematicPlantOptions {
  double kappa = 1.0;  ///< true longitudinal slip factor [-]
  double mu = 1.0;     ///< true steering slip factor [-]
  double wheelbase_m = 1.4;
  double antenna_offset_m = 0.4;
  SimpleSensorOptions sensors;
};

class KinematicPlant final : public Plant {
 public:
  KinematicPlant(const KinematicPlantOptions& options, const StateVec& x0, std::uint64_t seed);

  void actuate(const Command& cmd) override;
  void step(double dt_s) override;
  Measurement sample() override;
  Truth truth() const override { return truth_; }
  double time_s() const override { return t_s_; }

 private:
  KinematicPlantOptions options_;
  KinematicModel model_;
  AugVec z_;
  ControlVec u_ = ControlVec::Zero();
  double t_s_ = 0.0;
  // Integrals of the realized controls since the last sample.
  double int_u1_ = 0.0, int_u2_ = 0.0, int_t_ = 0.0;
  RandomStream gps_rng_, steer_rng_, wheel_rng_, rate_rng_;
  ScalarSensorFault steer_fault_, wheel_fault_, rate_fault_;
  Truth truth_;
};

}  // namespace ft
