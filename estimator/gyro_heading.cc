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
    const Eigen::Vector3d& w = y.gyro_B_radps;
    const double psi_dot =
        (std::sin(roll_rad) * w.y() + std::cos(roll_rad) * w.z()) / std::cos(pitch_rad);
    psi_rad_ += T * psi_dot;
    psi_rad_ += std::min(1.0, T / options_.tau_s) * wrapPi(beta_hat_rad - psi_rad_);
  }
  last_t_s_ = y.t_s;
  return psi_rad_;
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
