#pragma once
// The gyro's yaw rate in the heading estimate (docs/design.md, section 4). The paper's estimators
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

/// World yaw rate [rad/s] from the body rates w [rad/s] of a chassis tilted by roll and pitch
/// [rad] (Z-Y-X Euler angles).
double worldYawRate(const Eigen::Vector3d& w, double roll_rad, double pitch_rad);

// The gyro's yaw rate in the steering slip factor mu (docs/design.md, section 4). The paper's
// estimators see mu only through the GPS track's curvature, and their damping (needed against the
// bumps) makes the MHE's mu take tens of seconds to move: entering mud's first headland turn it
// holds 0.92 where the plant's mu averages 0.86 over the turn, and the NMPC runs wide. The gyro
// measures the turn directly: Eq. 1's yaw rate v tan(mu delta) / l gives one reading of mu delta
// per sample,
//
//   m_k = atan(l r_k / v_k),  v_k = kappa_hat u1_k,  delta_k the interval's mean steering angle,
//
// and this filter takes the exponentially weighted least-squares mu of m = mu delta over the
// readings, with the estimator's own mu_hat as a prior of weight c [rad^2]:
//
//   S = lambda S + delta_k^2,  P = lambda P + delta_k m_k,  mu = (P + c mu_hat) / (S + c),
//
// lambda = exp(-T / tau). A reading counts with delta^2, so the straight strips (delta of a few
// hundredths: delta^2 ~ 1e-3) leave the estimator's mu, and a turn (delta ~ 0.35: 0.12 per sample)
// outweighs it: with tau = 1 s and T = 0.2 s the sum S of a steady turn is 0.68 against c = 0.1,
// so the fit is 87 % the gyro's, most of it within a second. Readings below an estimated speed of
// 0.3 m/s are skipped. It replaces the estimate's mu, clamped to the estimator's bounds; the
// estimator's own state is left as it is. Without IMU data the estimator's mu passes and the sums
// restart. No allocation.
struct GyroSteeringOptions {
  double tau_s = 0.0;       ///< memory of the least-squares sums [s]; 0 = off (the paper's)
  double prior_rad2 = 0.1;  ///< weight c of the estimator's mu, in units of delta^2 [rad^2]
};

class GyroSteering {
 public:
  GyroSteering(const GyroSteeringOptions& options, double wheelbase_m)
      : options_(options), wheelbase_m_(wheelbase_m) {}

  bool enabled() const { return options_.tau_s > 0.0; }

  /// The fused mu at y's time from the estimator's mu_hat and kappa_hat, with the tilt (roll,
  /// pitch) [rad], clamped to [mu_min, mu_max]. Returns mu_hat unchanged when off.
  double update(const Measurement& y, double mu_hat, double kappa_hat, double roll_rad,
                double pitch_rad, double mu_min, double mu_max);

 private:
  GyroSteeringOptions options_;
  double wheelbase_m_;
  bool have_ = false;
  double last_t_s_ = 0.0;
  double last_delta_rad_ = 0.0;
  double S_ = 0.0;  // sum of lambda^j delta^2
  double P_ = 0.0;  // sum of lambda^j delta m
};

/// The keys gyro_steering.* (shared by the MHE and the EKF).
std::vector<KeySpec> gyroSteeringKeys();

GyroSteeringOptions gyroSteeringOptionsFrom(const ScenarioReader& sc);

}  // namespace ft
