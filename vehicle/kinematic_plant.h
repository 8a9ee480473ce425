#pragma once
// A plant that is the paper's kinematic model itself (Eq. 1) with its own true kappa, mu,
// integrated by RK4 at the physics rate, with ideal actuators and the sensor suite (sensor_suite.h;
// by default the paper's Gaussian sensors of Sec. 5): GPS at the antenna, the steering
// potentiometer, and the realized wheel speed and steering rate averaged over the last sample
// interval. For fast tests of the estimator and the controller before (and beside) the physical
// tractor. Frame W (x east, y north); SI units.

#include <cstdint>

#include "engine/interfaces.h"
#include "vehicle/kinematic_model.h"
#include "vehicle/sensor_suite.h"

namespace ft {

/// The paper's sensors (Sec. 5): Gaussian noise only, the GPS without tails, multipath, float
/// episodes or random dropouts (a scheduled dropout and the faults stay available).
SensorSuiteOptions paperSensors();

struct KinematicPlantOptions {
  double kappa = 1.0;                           ///< true longitudinal slip factor [-]
  double mu = 1.0;                              ///< true steering slip factor [-]
  double wheelbase_m = 1.4;                     ///< l [m]
  double antenna_offset_m = 0.4;                ///< GPS antenna behind the rear axle [m]
  SensorSuiteOptions sensors = paperSensors();  ///< noise and faults [m, rad, m/s, rad/s]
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
  double last_sample_t_s_ = 0.0;
  // Integrals of the realized controls since the last sample.
  double int_u1_ = 0.0, int_u2_ = 0.0, int_t_ = 0.0;
  SensorSuite sensors_;
  Truth truth_;
};

}  // namespace ft
