#include "vehicle/imu_sensor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

constexpr double kTs = 0.2;
constexpr int kSamples = 20000;
// Relative tolerance on a standard deviation estimated from kSamples draws (its own sd is
// 1/sqrt(2 kSamples) = 0.5 %).
constexpr double kSigmaTolerance = 0.03;

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sd = Eigen::Vector3d::Zero();
};

template <typename Fn>
Moments moments(Fn reading) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Vector3d v = reading(k);
    sum += v;
    sum2 += v.cwiseAbs2();
  }
  Moments m;
  m.mean = sum / kSamples;
  m.sd = (sum2 / kSamples - m.mean.cwiseAbs2()).cwiseSqrt();
  return m;
}

ImuTruth still() {
  ImuTruth t;
  t.rate_B_radps = Eigen::Vector3d(0.01, -0.02, 0.3);
  t.force_B_mps2 = Eigen::Vector3d(0.5, -0.2, 9.81);
  return t;
}

// The mean of white noise of density N over Ts has sd N / sqrt(Ts), on every axis.
TEST(ImuSensorTest, WhiteNoiseOfTheMeanHasTheDensityOverRootTs) {
  ImuOptions o;
  o.gyro = {1e-3, 0.0, {}};
  o.accel = {5e-3, 0.0, {}};
  ImuSensor imu(o, true, 7);
  const ImuTruth t = still();
  Measurement y;
  const Moments g = moments([&](int k) {
    imu.measure(t, (k + 1) * kTs, kTs, y);
    return y.gyro_B_radps;
  });
  ImuSensor imu2(o, true, 7);
  const Moments a = moments([&](int k) {
    imu2.measure(t, (k + 1) * kTs, kTs, y);
    return y.accel_B_mps2;
  });
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.sd(i) / (1e-3 / std::sqrt(kTs)), 1.0, kSigmaTolerance) << "gyro axis " << i;
    EXPECT_NEAR(a.sd(i) / (5e-3 / std::sqrt(kTs)), 1.0, kSigmaTolerance) << "accel axis " << i;
    EXPECT_NEAR(g.mean(i), t.rate_B_radps(i), 4.0 * g.sd(i) / std::sqrt(kSamples));
    EXPECT_NEAR(a.mean(i), t.force_B_mps2(i), 4.0 * a.sd(i) / std::sqrt(kSamples));
  }
}

// Bias instability: the reading's change from one sample to the next is the walk's step,
// sd B sqrt(Ts), when there is no white noise.
TEST(ImuSensorTest, BiasWalkStepsHaveTheDensityTimesRootTs) {
  ImuOptions o;
  o.gyro = {0.0, 1e-3, {}};
  o.accel = {0.0, 1e-2, {}};
  ImuSensor imu(o, true, 11);
  const ImuTruth t = still();
  Measurement y;
  imu.measure(t, kTs, kTs, y);
  Eigen::Vector3d g_last = y.gyro_B_radps, a_last = y.accel_B_mps2;
  Eigen::Vector3d a_sum2 = Eigen::Vector3d::Zero();
  const Moments g = moments([&](int k) {
    imu.measure(t, (k + 2) * kTs, kTs, y);
    const Eigen::Vector3d dg = y.gyro_B_radps - g_last;
    a_sum2 += (y.accel_B_mps2 - a_last).cwiseAbs2();
    g_last = y.gyro_B_radps;
    a_last = y.accel_B_mps2;
    return dg;
  });
  const Eigen::Vector3d a_sd = (a_sum2 / kSamples).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(g.sd(i) / (1e-3 * std::sqrt(kTs)), 1.0, kSigmaTolerance) << "gyro axis " << i;
    EXPECT_NEAR(a_sd(i) / (1e-2 * std::sqrt(kTs)), 1.0, kSigmaTolerance) << "accel axis " << i;
  }
}

// The fault keys act as on the other sensors: scale and offset on each axis, and a stuck
// window that holds the first reading inside it. noise=false switches noise and walk off.
TEST(ImuSensorTest, FaultsScaleOffsetAndStickEveryAxis) {
  ImuOptions o;
  o.gyro.fault.scale = 1.1;
  o.gyro.fault.bias = 0.02;
  o.accel.fault.stuck_start_s = 1.0;
  o.accel.fault.stuck_duration_s = 1.0;
  ImuSensor imu(o, false, 3);
  ImuTruth t = still();
  Measurement y;
  imu.measure(t, 0.2, kTs, y);
  EXPECT_TRUE(y.imu_valid);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(y.gyro_B_radps(i), 1.1 * t.rate_B_radps(i) + 0.02);
    EXPECT_DOUBLE_EQ(y.accel_B_mps2(i), t.force_B_mps2(i));
  }
  imu.measure(t, 1.0, kTs, y);
  const Eigen::Vector3d held = y.accel_B_mps2;
  t.force_B_mps2 *= 2.0;
  imu.measure(t, 1.6, kTs, y);
  EXPECT_EQ(y.accel_B_mps2, held);
  imu.measure(t, 2.0, kTs, y);
  EXPECT_EQ(y.accel_B_mps2, t.force_B_mps2);
}

}  // namespace
}  // namespace ft
