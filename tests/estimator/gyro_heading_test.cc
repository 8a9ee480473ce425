#include "estimator/gyro_heading.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

Measurement gyro(double t_s, double wz, double wy = 0.0) {
  Measurement y;
  y.t_s = t_s;
  y.imu_valid = true;
  y.gyro_B_radps = Eigen::Vector3d(0.0, wy, wz);
  return y;
}

// Off (tau 0): the estimator's heading passes unchanged.
TEST(GyroHeading, OffPassesTheEstimatorsHeading) {
  GyroHeading g(GyroHeadingOptions{0.0});
  EXPECT_FALSE(g.enabled());
  EXPECT_DOUBLE_EQ(g.update(gyro(0.0, 0.3), 1.25, 0.0, 0.0), 1.25);
  EXPECT_DOUBLE_EQ(g.update(gyro(0.2, 0.3), -0.5, 0.0, 0.0), -0.5);
}

// Against an estimator whose heading jumps about a steady turn, the fused heading follows the
// gyro's turn and keeps only a fraction of the jumps.
TEST(GyroHeading, FollowsTheGyroAndAttenuatesTheEstimatorsNoise) {
  GyroHeading g(GyroHeadingOptions{3.0});
  const double rate = 0.1, T = 0.2;
  double worst = 0.0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k * T;
    const double noise = (k % 2 == 0 ? 0.03 : -0.03);  // 0.03 rad of alternating error
    const double psi = g.update(gyro(t, rate), rate * t + noise, 0.0, 0.0);
    if (k > 50) worst = std::max(worst, std::abs(psi - rate * t));
  }
  EXPECT_LT(worst, 0.003);  // a tenth of the estimator's error
}

// A steady offset of the estimator's heading is followed with time constant tau.
TEST(GyroHeading, PulledToTheEstimatorWithTimeConstantTau) {
  GyroHeading g(GyroHeadingOptions{2.0});
  g.update(gyro(0.0, 0.0), 0.0, 0.0, 0.0);
  double psi = 0.0;
  for (int k = 1; k <= 10; ++k) psi = g.update(gyro(0.2 * k, 0.0), 0.1, 0.0, 0.0);
  // After 2 s = tau: 1 - (1 - 0.1)^10 of the step.
  EXPECT_NEAR(psi, 0.1 * (1.0 - std::pow(0.9, 10)), 1e-12);
}

// Tilted, the world yaw rate comes from the body rates: (sin(phi) w_y + cos(phi) w_z) / cos(theta).
TEST(GyroHeading, WorldYawRateFromTheTiltedBodyRates) {
  GyroHeading g(GyroHeadingOptions{1e3});
  const double roll = 0.2, pitch = -0.1;
  g.update(gyro(0.0, 0.0), 0.0, roll, pitch);
  const double psi = g.update(gyro(0.2, 0.5, 0.3), 0.0, roll, pitch);
  const double rate = (std::sin(roll) * 0.3 + std::cos(roll) * 0.5) / std::cos(pitch);
  EXPECT_NEAR(psi, 0.2 * rate * (1.0 - 0.2 / 1e3), 1e-12);
}

// A sample without IMU data passes the estimator's heading and restarts the filter from it.
TEST(GyroHeading, WithoutImuDataPassesAndRestarts) {
  GyroHeading g(GyroHeadingOptions{3.0});
  g.update(gyro(0.0, 1.0), 0.0, 0.0, 0.0);
  g.update(gyro(0.2, 1.0), 0.0, 0.0, 0.0);
  Measurement none;
  none.t_s = 0.4;
  EXPECT_DOUBLE_EQ(g.update(none, 0.7, 0.0, 0.0), 0.7);
  EXPECT_DOUBLE_EQ(g.update(gyro(0.6, 1.0), 0.9, 0.0, 0.0), 0.9);
}

// Across +-pi the pull takes the short way round.
TEST(GyroHeading, PullTakesTheShortWayAcrossPi) {
  GyroHeading g(GyroHeadingOptions{1.0});
  g.update(gyro(0.0, 0.0), M_PI - 0.01, 0.0, 0.0);
  const double psi = g.update(gyro(0.2, 0.0), -M_PI + 0.01, 0.0, 0.0);
  EXPECT_NEAR(psi, M_PI - 0.01 + 0.2 * 0.02, 1e-12);
}

}  // namespace
}  // namespace ft
