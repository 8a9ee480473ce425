#include "estimator/gyro_heading.h"

#include <algorithm>
#include <cmath>

#include "engine/angles.h"

namespace ft {

double GyroHeading::update(const Measurement& y, double beta_hat_rad, double roll_rad,
                           double pitch_rad) {
  if (!enabled()) return beta_hat_rad;
  if (!y.imu_valid) {
    have_ = false;
    return beta_hat_rad;
  }
  if (!have_) {
    psi_rad_ = beta_hat_rad;
    have_ = true;
  } else {
    const double T = std::max(0.0, y.t_s - last_t_s_);
    const double psi_dot = worldYawRate(y.gyro_B_radps, roll_rad, pitch_rad);
    psi_rad_ += T * psi_dot;
    psi_rad_ += std::min(1.0, T / options_.tau_s) * wrapPi(beta_hat_rad - psi_rad_);
  }
  last_t_s_ = y.t_s;
  return psi_rad_;
}

double worldYawRate(const Eigen::Vector3d& w, double roll_rad, double pitch_rad) {
  return (std::sin(roll_rad) * w.y() + std::cos(roll_rad) * w.z()) / std::cos(pitch_rad);
}

double GyroSteering::update(const Measurement& y, double mu_hat, double kappa_hat, double roll_rad,
                            double pitch_rad, double mu_min, double mu_max) {
  if (!enabled()) return mu_hat;
  if (!y.imu_valid) {
    have_ = false;
    return mu_hat;
  }
  if (!have_) {
    S_ = 0.0;
    P_ = 0.0;
    have_ = true;
  } else {
    const double T = std::max(0.0, y.t_s - last_t_s_);
    const double lambda = std::exp(-T / options_.tau_s);
    S_ *= lambda;
    P_ *= lambda;
    const double v = kappa_hat * y.u1_mps;
    if (v >= 0.3 && T > 0.0) {
      // The gyro's and the wheel speed's readings are means over the interval; so is delta.
      const double delta = 0.5 * (last_delta_rad_ + y.delta_rad);
      const double m =
          std::atan(wheelbase_m_ * worldYawRate(y.gyro_B_radps, roll_rad, pitch_rad) / v);
      S_ += delta * delta;
      P_ += delta * m;
    }
  }
  last_t_s_ = y.t_s;
  last_delta_rad_ = y.delta_rad;
  const double c = options_.prior_rad2;
  return std::clamp((P_ + c * mu_hat) / (S_ + c), mu_min, mu_max);
}

std::vector<KeySpec> gyroSteeringKeys() {
  using namespace keys;
  // clang-format off
  return {
    real("gyro_steering.tau_s", "s", 0.0, closed(0, 1000), "the estimate's steering slip factor mu is the least-squares fit of the gyro's yaw rate to Eq. 1 over readings of this memory, weighted by delta^2; 0 = off (the paper's)"),
    real("gyro_steering.prior_rad2", "rad^2", 0.1, closed(1e-6, 1e3), "weight of the estimator's own mu in that fit, in units of the readings' delta^2 (a turn at 0.35 rad gives 0.12 a sample)"),
  };
  // clang-format on
}

GyroSteeringOptions gyroSteeringOptionsFrom(const ScenarioReader& sc) {
  GyroSteeringOptions o;
  o.tau_s = sc.getDouble("gyro_steering.tau_s");
  o.prior_rad2 = sc.getDouble("gyro_steering.prior_rad2");
  return o;
}

std::vector<KeySpec> gyroHeadingKeys() {
  using namespace keys;
  // clang-format off
  return {
    real("gyro_heading.tau_s", "s", 0.0, closed(0, 1000), "the estimate's heading follows the gyro's yaw rate and is pulled toward the estimator's own with this time constant; 0 = off (the paper's)"),
  };
  // clang-format on
}

GyroHeadingOptions gyroHeadingOptionsFrom(const ScenarioReader& sc) {
  GyroHeadingOptions o;
  o.tau_s = sc.getDouble("gyro_heading.tau_s");
  return o;
}

}  // namespace ft
