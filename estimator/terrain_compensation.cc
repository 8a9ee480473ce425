#include "estimator/terrain_compensation.h"

#include <algorithm>
#include <cmath>

namespace ft {

TerrainCompensation::TerrainCompensation(const TerrainCompensationOptions& options)
    : options_(options) {}

Eigen::Vector2d TerrainCompensation::update(const Measurement& y, double speed_mps) {
  if (!options_.enabled || !y.imu_valid) return Eigen::Vector2d::Zero();
  const Eigen::Vector3d& w = y.gyro_B_radps;
  const Eigen::Vector3d& f = y.accel_B_mps2;
  const double f_y = f.y() - speed_mps * w.z();
  const double roll_a = std::atan2(f_y, f.z());
  const double pitch_a = std::atan2(f.x(), std::hypot(f_y, f.z()));
  if (!have_tilt_) {
    roll_rad_ = roll_a;
    pitch_rad_ = pitch_a;
    have_tilt_ = true;
  } else {
    const double T = std::max(0.0, y.t_s - last_t_s_);
    const double sp = std::sin(roll_rad_), cp = std::cos(roll_rad_);
    const double d_roll = T * (w.x() - std::tan(pitch_rad_) * (sp * w.y() + cp * w.z()));
    const double d_pitch = -T * (cp * w.y() - sp * w.z());
    const double k = std::min(1.0, T / options_.tilt_tau_s);
    const double roll_mid = roll_rad_ + 0.5 * d_roll, pitch_mid = pitch_rad_ + 0.5 * d_pitch;
    roll_rad_ += d_roll + k * (roll_a - roll_mid);
    pitch_rad_ += d_pitch + k * (pitch_a - pitch_mid);
  }
  last_t_s_ = y.t_s;
  const double h = options_.antenna_height_m - options_.axle_height_m;
  const double d = options_.antenna_offset_m;
  return Eigen::Vector2d(
      d * (1.0 - std::cos(pitch_rad_)) - h * std::cos(roll_rad_) * std::sin(pitch_rad_),
      -h * std::sin(roll_rad_));
}

Eigen::Vector2d TerrainCompensation::apply(const Eigen::Vector2d& gps_W_m,
                                           const Eigen::Vector2d& c_B_m, double beta_rad) {
  const double c = std::cos(beta_rad), s = std::sin(beta_rad);
  return gps_W_m - Eigen::Vector2d(c * c_B_m.x() - s * c_B_m.y(), s * c_B_m.x() + c * c_B_m.y());
}

std::vector<KeySpec> terrainCompensationKeys() {
  using namespace keys;
  // clang-format off
  return {
    flag("terrain_compensation.enabled", false, "the estimator moves each GPS fix by the antenna's lever arm under the IMU's roll and pitch (on in stack=fieldtrack)"),
    real("terrain_compensation.axle_height_m", "m", 0.39, closed(0, 3), "rear-axle centre above the ground at rest: the lever arm's foot (antenna height less this)"),
    real("terrain_compensation.tilt_tau_s", "s", 5.0, closed(0.05, 1000), "time constant with which the accelerometer's tilt corrects the gyro-integrated roll and pitch"),
  };
  // clang-format on
}

TerrainCompensationOptions terrainCompensationOptionsFrom(const ScenarioReader& sc) {
  TerrainCompensationOptions o;
  o.enabled = sc.getBool("terrain_compensation.enabled");
  o.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  o.antenna_height_m = sc.getDouble("sensors.gps.antenna_height_m");
  o.axle_height_m = sc.getDouble("terrain_compensation.axle_height_m");
  o.tilt_tau_s = sc.getDouble("terrain_compensation.tilt_tau_s");
  return o;
}

}  // namespace ft
