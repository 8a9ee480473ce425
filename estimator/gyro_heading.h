#pragma once
// The gyro's yaw rate in the heading estimate (docs/design.md, section 10). The paper's estimators
// infer the heading from the GPS track through the kinematic model, which has none of the yaw kicks
// the bumps give the chassis; on the paper's field the MHE's newest heading is off by 0.025 rad
// (1.4 deg) RMS, and at 1.5 m/s that is centimetres of cross-track drift per second for the
// controller to chase. The gyro measures those kicks directly. This complementary filter runs
// after the estimator, at the sample rate:
//
//   psi_dot = (sin(phi) w_y + cos(phi) w_z) / cos(theta)   (world yaw rate, Z-Y-X Euler angles)
//   psi    += T psi_dot                                     (the gyro's interval mean: exact)
//   psi    += min(1, T / tau) wrap(beta_hat - psi)           (pulled to the estimator's heading)
//
// with the roll phi and pitch theta of the terrain compensation's tilt filter (0 when it is off),
// and replaces the estimate's heading with psi. The gyro's white noise (3e-4 rad/s/sqrt(Hz)) and
// bias walk integrate to well under a milliradian within tau; the estimator's heading keeps the
// long-term reference. Without IMU data (a sample without imu_valid, or a plant that has no IMU)
// the estimator's heading passes unchanged and the filter restarts from it. No allocation.

#include "engine/scenario_key.h"
#include "engine/types.h"

#include <vector>

namespace ft {

struct GyroHeadingOptions {
  double tau_s = 0.0;  ///< pull toward the estimator's heading [s]; 0 = off (the paper's)
};

class GyroHeading {
 public:
  explicit GyroHeading(const GyroHeadingOptions& options) : options_(options) {}

  bool enabled() const { return options_.tau_s > 0.0; }

  /// The fused heading at y's time, from the estimator's heading beta_hat [rad] and y's gyro
  /// means, with the tilt (roll, pitch) [rad]. Returns beta_hat unchanged when off.
  double update(const Measurement& y, double beta_hat_rad, double roll_rad, double pitch_rad);

  /// Forget the filter's state (the estimator restarted).
  void reset() { have_ = false; }

 private:
  GyroHeadingOptions options_;
  bool have_ = false;
  double psi_rad_ = 0.0;
  double last_t_s_ = 0.0;
};

/// The key gyro_heading.tau_s (shared by the MHE and the EKF).
std::vector<KeySpec> gyroHeadingKeys();

GyroHeadingOptions gyroHeadingOptionsFrom(const ScenarioReader& sc);

}  // namespace ft
