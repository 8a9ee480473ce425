#pragma once
// Value types shared by every module.
// Frames: world W is x east, y north, z up, origin at the field's centre; vehicle frame B is
// x forward, y left, z up. SI units throughout; degrees only at the edges (scenario files, plots).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>

namespace ft {

/// Dimensions of the paper's kinematic model (Sec. 2, Eq. 1).
inline constexpr int kNx = 4;          ///< states (x_pos, y_pos, beta, delta)
inline constexpr int kNu = 2;          ///< controls (u1 wheel speed, u2 steering rate)
inline constexpr int kNp = 2;          ///< parameters (kappa, mu)
inline constexpr int kNz = kNx + kNp;  ///< state augmented with the parameters (p' = 0)
inline constexpr int kNyState = 3;     ///< state-dependent measurements (gps x, gps y, delta)

using StateVec = Eigen::Matrix<double, kNx, 1>;
using ControlVec = Eigen::Matrix<double, kNu, 1>;
using ParamVec = Eigen::Matrix<double, kNp, 1>;
using AugVec = Eigen::Matrix<double, kNz, 1>;

/// Index names into StateVec, ControlVec, ParamVec and AugVec; never raw numbers.
struct Ix {
  static constexpr int x = 0;      ///< rear-axle centre east [m]
  static constexpr int y = 1;      ///< rear-axle centre north [m]
  static constexpr int beta = 2;   ///< heading [rad], never wrapped inside the solvers
  static constexpr int delta = 3;  ///< realized (bicycle-equivalent) steering angle [rad]
  static constexpr int kappa = 4;  ///< longitudinal slip factor in AugVec [-]
  static constexpr int mu = 5;     ///< steering slip factor in AugVec [-]
  static constexpr int u1 = 0;     ///< wheel speed [m/s]
  static constexpr int u2 = 1;     ///< steering rate [rad/s]
  static constexpr int p_kappa = 0;
  static constexpr int p_mu = 1;
};

/// (x, p) stacked into the augmented state the shooting solvers integrate.
inline AugVec augment(const StateVec& x, const ParamVec& p) {
  AugVec z;
  z << x, p;
  return z;
}

/// Segment label of a sample (docs/design.md, section 9).
enum class Segment : std::uint8_t { kApproach, kStrip, kHeadland };

inline const char* segmentName(Segment s) {
  switch (s) {
    case Segment::kApproach:
      return "approach";
    case Segment::kStrip:
      return "strip";
    case Segment::kHeadland:
      return "headland";
  }
  return "unknown";
}

/// The command the controller hands to the actuators.
struct Command {
  double u1_mps = 0.0;    ///< wheel-speed command [m/s]
  double u2_radps = 0.0;  ///< steering-rate command [rad/s]
  bool brake = false;     ///< lock the wheels (safe stop)
  bool implement_raised = false;  ///< the implement is lifted out of the ground (no draft)
};

/// One sensor sample at t_s (docs/design.md, section 4 for the time alignment).
struct Measurement {
  double t_s = 0.0;
  Eigen::Vector2d gps_W_m = Eigen::Vector2d::Zero();  ///< antenna position [m]
  bool gps_valid = true;
  double delta_rad = 0.0;  ///< steering potentiometer, bicycle-equivalent [rad]
  double u1_mps = 0.0;     ///< wheel speed over the last interval [m/s]
  double u2_radps = 0.0;   ///< steering rate over the last interval [rad/s]
  /// When each sensor last produced a new reading [s]: t_s for a sensor that updates every
  /// sample, older for one that has stopped updating; NaN where the plant gives no stamps.
  double gps_stamp_s = std::numeric_limits<double>::quiet_NaN();
  double delta_stamp_s = std::numeric_limits<double>::quiet_NaN();
  double u1_stamp_s = std::numeric_limits<double>::quiet_NaN();
  double u2_stamp_s = std::numeric_limits<double>::quiet_NaN();
  /// The IMU (vehicle/imu_sensor.h), in its frame (= B), means over the last interval. Only the
  /// Bullet tractor carries one; the kinematic plant, whose model has no attitude, leaves
  /// imu_valid false and both vectors zero.
  bool imu_valid = false;
  Eigen::Vector3d gyro_B_radps = Eigen::Vector3d::Zero();  ///< angular rate [rad/s]
  Eigen::Vector3d accel_B_mps2 = Eigen::Vector3d::Zero();  ///< specific force a - g [m/s^2]
};

/// Ground truth the plant exposes at a sample (docs/design.md, section 8).
struct Truth {
  double t_s = 0.0;
  StateVec x = StateVec::Zero();  ///< rear-axle pose and steering angle
  double kappa = 1.0;             ///< true longitudinal slip factor over the last interval
  double mu = 1.0;                ///< true steering slip factor (NaN where undefined)
  double u1_mps = 0.0;            ///< realized wheel speed over the last interval
  double u2_radps = 0.0;          ///< realized steering rate over the last interval
  // Physical plant only (zero on the kinematic plant). Wheels in the order FL, FR, RL, RR.
  double z_m = 0.0;                        ///< rear-axle centre height [m]
  double roll_rad = 0.0;                   ///< chassis roll, + = left side up [rad]
  double pitch_rad = 0.0;                  ///< chassis pitch, + = nose up [rad]
  double mu_delta_rad = 0.0;               ///< atan(l yaw_rate / v) over the last interval [rad]
  std::array<double, 4> slip_ratio{};      ///< longitudinal slip state, + = driving [-]
  std::array<double, 4> slip_angle_rad{};  ///< slip angle, + = contact sliding left [rad]
  std::array<double, 4> normal_load_n{};   ///< tire normal load [N]
};

/// What an estimator hands to the controller.
struct Estimate {
  StateVec x = StateVec::Zero();
  ParamVec p = ParamVec::Ones();
  double u1_hat_mps = 0.0;  ///< latest wheel-speed estimate (the NMPC's speed reference)
  bool valid = true;
};

}  // namespace ft
