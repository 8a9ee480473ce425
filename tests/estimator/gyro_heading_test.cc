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

// A steady turn: the gyro's yaw rate v tan(mu delta) / l gives mu, whatever the estimator says.
Measurement turning(double t_s, double delta, double u1, double mu, double l, double kappa = 1.0) {
  Measurement y = gyro(t_s, kappa * u1 * std::tan(mu * delta) / l);
  y.delta_rad = delta;
  y.u1_mps = u1;
  return y;
}

TEST(GyroSteering, OffPassesTheEstimatorsMu) {
  GyroSteering g(GyroSteeringOptions{0.0, 0.1}, 1.4);
  EXPECT_FALSE(g.enabled());
  EXPECT_DOUBLE_EQ(g.update(turning(0.0, 0.3, 1.5, 0.7, 1.4), 0.93, 1.0, 0.0, 0.0, 0.2, 1.0), 0.93);
  EXPECT_DOUBLE_EQ(g.update(turning(0.2, 0.3, 1.5, 0.7, 1.4), 0.91, 1.0, 0.0, 0.0, 0.2, 1.0), 0.91);
}

// In a turn the fit moves to the gyro's mu within a few memories; the least-squares form
// (P + c mu_hat) / (S + c) is checked against its sums.
TEST(GyroSteering, ATurnTakesTheGyrosMuWithinAFewMemories) {
  const double l = 1.4, tau = 1.0, c = 0.1, T = 0.2, delta = 0.35, mu = 0.72, kappa = 0.9;
  GyroSteering g(GyroSteeringOptions{tau, c}, l);
  double fused = g.update(turning(0.0, delta, 1.6, mu, l, kappa), 0.93, kappa, 0.0, 0.0, 0.2, 1.0);
  EXPECT_DOUBLE_EQ(fused, 0.93);  // no reading yet: the estimator's mu
  double S = 0.0, P = 0.0;
  const double lambda = std::exp(-T / tau);
  for (int k = 1; k <= 25; ++k) {
    fused = g.update(turning(k * T, delta, 1.6, mu, l, kappa), 0.93, kappa, 0.0, 0.0, 0.2, 1.0);
    S = lambda * S + delta * delta;
    P = lambda * P + delta * (mu * delta);
    EXPECT_NEAR(fused, (P + c * 0.93) / (S + c), 1e-12) << "sample " << k;
  }
  // After 5 s (five memories) the sums are steady, S = delta^2 / (1 - lambda), and the fit is
  // that far from the prior: 87 % of the way from the estimator's 0.93 to the gyro's mu.
  const double S_inf = delta * delta / (1.0 - lambda);
  EXPECT_NEAR(fused, (S_inf * mu + c * 0.93) / (S_inf + c), 2e-3);
  EXPECT_LT(fused - mu, 0.14 * (0.93 - mu));
}

// On a straight strip (delta of a few hundredths) the readings barely count: the estimator's mu
// stays, even when the bumps' yaw kicks would say mu is anything.
TEST(GyroSteering, StraightDrivingLeavesTheEstimatorsMu) {
  GyroSteering g(GyroSteeringOptions{1.0, 0.1}, 1.4);
  double fused = 0.0;
  for (int k = 0; k <= 50; ++k) {
    Measurement y = gyro(0.2 * k, (k % 2 == 0 ? 0.05 : -0.05));  // yaw kicks of 0.05 rad/s
    y.delta_rad = 0.02;
    y.u1_mps = 1.5;
    fused = g.update(y, 0.9, 1.0, 0.0, 0.0, 0.2, 1.0);
  }
  EXPECT_NEAR(fused, 0.9, 0.05);
}

// Below 0.3 m/s of estimated speed no reading is taken; the fit is clamped to the bounds; a
// sample without IMU data passes the estimator's mu and restarts the sums.
TEST(GyroSteering, SlowSamplesSkippedFitClampedAndRestartedWithoutImu) {
  const double l = 1.4;
  GyroSteering slow(GyroSteeringOptions{1.0, 0.1}, l);
  double fused = 0.0;
  for (int k = 0; k <= 20; ++k) {
    fused = slow.update(turning(0.2 * k, 0.35, 0.25, 0.5, l), 0.9, 1.0, 0.0, 0.0, 0.2, 1.0);
  }
  EXPECT_DOUBLE_EQ(fused, 0.9);
  GyroSteering g(GyroSteeringOptions{1.0, 0.1}, l);
  for (int k = 0; k <= 20; ++k) {
    fused = g.update(turning(0.2 * k, 0.35, 1.5, 0.05, l), 0.9, 1.0, 0.0, 0.0, 0.2, 1.0);
  }
  EXPECT_DOUBLE_EQ(fused, 0.2);  // the fit's 0.16, clamped to the lower bound
  Measurement none;
  none.t_s = 4.4;
  EXPECT_DOUBLE_EQ(g.update(none, 0.85, 1.0, 0.0, 0.0, 0.2, 1.0), 0.85);
  EXPECT_DOUBLE_EQ(g.update(turning(4.6, 0.35, 1.5, 0.05, l), 0.85, 1.0, 0.0, 0.0, 0.2, 1.0), 0.85);
}

}  // namespace
}  // namespace ft
