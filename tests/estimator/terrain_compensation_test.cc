#include "estimator/terrain_compensation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace ft {
namespace {

constexpr double kG = 9.81;
constexpr double kTs = 0.2;
constexpr double kD = 0.4;       // antenna behind the rear axle [m]
constexpr double kLever = 1.61;  // antenna above the rear axle [m]

TerrainCompensationOptions on() {
  TerrainCompensationOptions o;
  o.enabled = true;
  o.antenna_offset_m = kD;
  o.antenna_height_m = 0.39 + kLever;
  o.axle_height_m = 0.39;
  return o;
}

Eigen::Matrix3d rotation(double beta, double pitch, double roll) {
  return (Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// An IMU sample of a chassis held still at the rotation R.
Measurement still(const Eigen::Matrix3d& R, double t_s) {
  Measurement y;
  y.t_s = t_s;
  y.imu_valid = true;
  y.accel_B_mps2 = R.transpose() * Eigen::Vector3d(0.0, 0.0, kG);
  return y;
}

// The corrected fix of a tilted chassis is where Eq. 6 puts the antenna of the rear axle:
// p_ra - d (cos beta, sin beta), for roll and pitch of either sign.
TEST(TerrainCompensationTest, CorrectedFixIsTheFlatModelsAntennaOfTheTrueRearAxle) {
  const Eigen::Vector3d p_ra(3.0, -2.0, 0.4);
  const Eigen::Vector3d a_B(-kD, 0.0, kLever);
  for (const double roll : {-0.15, 0.0, 0.1}) {
    for (const double pitch : {-0.1, 0.05}) {
      const double beta = 0.7;
      const Eigen::Matrix3d R = rotation(beta, pitch, roll);
      TerrainCompensation tc(on());
      const Eigen::Vector2d c_B = tc.update(still(R, 0.0), 0.0);
      const Eigen::Vector2d antenna = (p_ra + R * a_B).head<2>();
      const Eigen::Vector2d fix = TerrainCompensation::apply(antenna, c_B, beta);
      const Eigen::Vector2d flat =
          p_ra.head<2>() - kD * Eigen::Vector2d(std::cos(beta), std::sin(beta));
      EXPECT_NEAR(tc.roll_rad(), roll, 1e-12);
      EXPECT_NEAR(tc.pitch_rad(), pitch, 1e-12);
      EXPECT_LT((fix - flat).norm(), 1e-9) << "roll " << roll << " pitch " << pitch;
    }
  }
  // 10 deg of roll moves this antenna by h sin(10 deg), 0.28 m, sideways.
  TerrainCompensation tc(on());
  const Eigen::Vector2d c_B = tc.update(still(rotation(0.0, 0.0, 10.0 * M_PI / 180.0), 0.0), 0.0);
  EXPECT_NEAR(c_B.y(), -kLever * std::sin(10.0 * M_PI / 180.0), 1e-12);
}

// The gyro carries the tilt through bumps faster than the accelerometer's correction: a roll
// oscillation of 0.1 rad at 1.5 Hz (a bump every metre at 1.5 m/s), seen through interval means
// of the rate and of a specific force shaken by 0.5 m/s^2 of lateral vibration, is tracked at
// the sample instants within 3 mrad (5 mm at the antenna) once the start is over, with the
// default time constant.
TEST(TerrainCompensationTest, GyroCarriesTheRollThroughBumps) {
  const double amp = 0.1, omega = 2.0 * M_PI * 1.5;
  auto roll = [&](double t) { return amp * std::sin(omega * t); };
  TerrainCompensation tc(on());
  tc.update(still(Eigen::Matrix3d::Identity(), 0.0), 0.0);
  double worst = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const double t = k * kTs;
    Measurement y;
    y.t_s = t;
    y.imu_valid = true;
    y.gyro_B_radps = Eigen::Vector3d((roll(t) - roll(t - kTs)) / kTs, 0.0, 0.0);
    // The mean of g sin(roll) over the interval, plus vibration that averages out slowly.
    const double mean_sin = (std::cos(omega * (t - kTs)) - std::cos(omega * t)) / (omega * kTs);
    y.accel_B_mps2 = Eigen::Vector3d(0.0, kG * amp * mean_sin + 0.5 * std::sin(7.3 * t), kG);
    tc.update(y, 0.0);
    if (t > 10.0) worst = std::max(worst, std::abs(tc.roll_rad() - roll(t)));
  }
  std::printf("worst roll error %.5f rad\n", worst);
  EXPECT_LT(worst, 3e-3);
}

// In a level turn the accelerometer feels the centripetal v w_z sideways; the filter takes it
// off and keeps the roll at zero (uncompensated it would settle at atan(v w_z / g) = 2.6 deg).
TEST(TerrainCompensationTest, CentripetalAccelerationIsNotTakenForRoll) {
  const double v = 1.5, w_z = 0.3;
  TerrainCompensation tc(on());
  tc.update(still(Eigen::Matrix3d::Identity(), 0.0), v);
  for (int k = 1; k <= 100; ++k) {
    Measurement y;
    y.t_s = k * kTs;
    y.imu_valid = true;
    y.gyro_B_radps = Eigen::Vector3d(0.0, 0.0, w_z);
    y.accel_B_mps2 = Eigen::Vector3d(0.0, v * w_z, kG);
    tc.update(y, v);
  }
  EXPECT_NEAR(tc.roll_rad(), 0.0, 1e-9);
  EXPECT_NEAR(tc.pitch_rad(), 0.0, 1e-9);
}

// Off (the paper's stack), or without IMU data (the kinematic plant), the fix passes unchanged.
TEST(TerrainCompensationTest, OffOrWithoutImuTheFixPassesUnchanged) {
  const Measurement tilted = still(rotation(0.0, 0.1, 0.2), 0.0);
  TerrainCompensation off(TerrainCompensationOptions{});
  EXPECT_EQ(off.update(tilted, 1.0), Eigen::Vector2d::Zero());
  TerrainCompensation no_imu(on());
  Measurement y = tilted;
  y.imu_valid = false;
  EXPECT_EQ(no_imu.update(y, 1.0), Eigen::Vector2d::Zero());
  const Eigen::Vector2d fix(1.25, -3.5);
  EXPECT_EQ(TerrainCompensation::apply(fix, Eigen::Vector2d::Zero(), 0.4), fix);
}

}  // namespace
}  // namespace ft
