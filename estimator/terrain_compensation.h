#pragma once
// Terrain compensation, as commercial autosteer does it: the GPS antenna sits h above the rear
// axle on a roll bar, so the chassis' roll and pitch move the fix sideways and along the track
// (10 deg of roll under h = 1.6 m: 0.28 m), which the paper's flat measurement model (Eq. 6)
// takes for the rear axle's motion. This moves each fix to where the flat model expects the
// antenna, from a tilt estimate of the IMU's means (vehicle/imu_sensor.h).
//
// Lever arm. The antenna is at a_B = (-d, 0, h) from the rear-axle centre; with
// R_WB = R_z(beta) R_y(-theta) R_x(phi) (roll phi + = left side up, pitch theta + = nose up) its
// horizontal offset is R_z(beta) (-d cos(theta) - h cos(phi) sin(theta), -h sin(phi)), of which
// Eq. 6 models R_z(beta) (-d, 0). The difference
//   c_B = (d (1 - cos theta) - h cos(phi) sin(theta),  -h sin(phi))
// rotated by the estimated heading is taken off the fix: y_gps - R_z(beta_hat) c_B. An error in
// beta_hat moves the correction by |c_B| times it (1 cm for 0.3 m and 2 deg).
//
// Tilt (a complementary filter at the sample rate). The gyro's mean rate over the interval T is
// the angle increment over T / T, exact for a rate of any frequency below the IMU's own, so
//   phi   += T (w_x + tan(theta_s) (sin(phi) w_y + cos(phi) w_z))
//   theta -= T (cos(phi) w_y - sin(phi) w_z)        (Z-Y-X Euler rates, theta_s = -theta)
// tracks the bumps; the accelerometer's mean specific force, less the centripetal acceleration
// v w_z of a turn, gives the tilt the bias of that integration is pulled toward with time
// constant tau:
//   phi_a = atan2(f_y - v w_z, f_z),  theta_a = atan2(f_x, sqrt((f_y - v w_z)^2 + f_z^2)),
// compared with the estimate at the middle of the interval, where the means belong. The first
// IMU sample sets the tilt from the accelerometer alone (the tractor starts at rest).

#include <Eigen/Core>

#include <vector>

#include "engine/scenario_key.h"
#include "engine/types.h"

namespace ft {

struct TerrainCompensationOptions {
  bool enabled = false;           ///< off: the fixes pass unchanged (the paper's Eq. 6)
  double antenna_offset_m = 0.4;  ///< d, antenna behind the rear axle [m]
  double antenna_height_m = 2.0;  ///< antenna above the ground at rest [m]
  double axle_height_m = 0.39;    ///< rear-axle centre above the ground at rest [m]
  double tilt_tau_s = 5.0;        ///< time constant of the accelerometer correction [s], > 0
  double gravity_mps2 = 9.81;     ///< [m/s^2]
};

class TerrainCompensation {
 public:
  explicit TerrainCompensation(const TerrainCompensationOptions& options);

  bool enabled() const { return options_.enabled; }

  /// Updates the tilt with y's IMU means (nothing without IMU data) and returns the fix's
  /// correction c_B in the vehicle's horizontal axes (forward, left) [m]. speed_mps is the
  /// rear axle's speed over the interval, for the centripetal term.
  Eigen::Vector2d update(const Measurement& y, double speed_mps);

  /// The fix moved to the flat model's antenna: gps - R_z(beta) c_B [m].
  static Eigen::Vector2d apply(const Eigen::Vector2d& gps_W_m, const Eigen::Vector2d& c_B_m,
                               double beta_rad);

  double roll_rad() const { return roll_rad_; }
  double pitch_rad() const { return pitch_rad_; }

 private:
  TerrainCompensationOptions options_;
  bool have_tilt_ = false;
  double roll_rad_ = 0.0, pitch_rad_ = 0.0;
  double last_t_s_ = 0.0;
};

/// The keys terrain_compensation.* (shared, declared identically, by the MHE and the EKF).
std::vector<KeySpec> terrainCompensationKeys();

/// The options from the scenario: terrain_compensation.*, the antenna's offset and height.
TerrainCompensationOptions terrainCompensationOptionsFrom(const ScenarioReader& sc);

}  // namespace ft
