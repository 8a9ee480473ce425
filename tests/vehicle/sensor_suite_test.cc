#include "vehicle/sensor_suite.h"

#include <gtest/gtest.h>

namespace ft {
namespace {

SensedTruth someTruth() {
  SensedTruth s;
  s.antenna_W_m = Eigen::Vector2d(3.0, -4.0);
  s.steer_angle_rad = 0.2;
  s.wheel_speed_mps = 1.5;
  s.steer_rate_radps = -0.1;
  return s;
}

TEST(SensorSuiteTest, WithoutNoiseTheSensorsReadTheTruth) {
  SensorSuiteOptions o;
  o.noise = false;
  SensorSuite suite(o, 7, "sensors.gps.core");
  const SensedTruth s = someTruth();
  for (int k = 0; k < 20; ++k) {
    const Measurement y = suite.measure(s, 0.2 * k, 0.2);
    EXPECT_EQ(y.gps_W_m, s.antenna_W_m);
    EXPECT_TRUE(y.gps_valid);
    EXPECT_EQ(y.delta_rad, s.steer_angle_rad);
    EXPECT_EQ(y.u1_mps, s.wheel_speed_mps);
    EXPECT_EQ(y.u2_radps, s.steer_rate_radps);
  }
}

TEST(SensorSuiteTest, TheSameSeedGivesTheSameMeasurements) {
  SensorSuite a(SensorSuiteOptions{}, 3, "sensors.gps.core"),
      b(SensorSuiteOptions{}, 3, "sensors.gps.core");
  for (int k = 0; k < 20; ++k) {
    const Measurement ya = a.measure(someTruth(), 0.2 * k, 0.2);
    const Measurement yb = b.measure(someTruth(), 0.2 * k, 0.2);
    EXPECT_EQ(ya.gps_W_m, yb.gps_W_m);
    EXPECT_EQ(ya.delta_rad, yb.delta_rad);
    EXPECT_EQ(ya.u1_mps, yb.u1_mps);
    EXPECT_EQ(ya.u2_radps, yb.u2_radps);
  }
}

// The GPS core's stream is the plant's; the actuation sensors' streams are the suite's.
TEST(SensorSuiteTest, TheGpsStreamNameMovesOnlyTheGps) {
  SensorSuite a(SensorSuiteOptions{}, 3, "sensors.gps"), b(SensorSuiteOptions{}, 3, "other");
  const Measurement ya = a.measure(someTruth(), 0.0, 0.2), yb = b.measure(someTruth(), 0.0, 0.2);
  EXPECT_NE(ya.gps_W_m, yb.gps_W_m);
  EXPECT_EQ(ya.delta_rad, yb.delta_rad);
  EXPECT_EQ(ya.u1_mps, yb.u1_mps);
}

// A sensor's own noise flag silences that sensor alone; every stream still draws, so the others
// read exactly what they read with every sensor noisy.
TEST(SensorSuiteTest, ASensorsNoiseFlagSilencesOnlyThatSensor) {
  SensorSuiteOptions quiet;
  quiet.wheel_speed_noise = false;
  quiet.gps.position_error = false;
  SensorSuite a(SensorSuiteOptions{}, 5, "sensors.gps.core"), b(quiet, 5, "sensors.gps.core");
  for (int k = 0; k < 20; ++k) {
    const Measurement ya = a.measure(someTruth(), 0.2 * k, 0.2);
    const Measurement yb = b.measure(someTruth(), 0.2 * k, 0.2);
    EXPECT_EQ(yb.u1_mps, someTruth().wheel_speed_mps);
    EXPECT_EQ(ya.gps_valid, yb.gps_valid);
    if (yb.gps_valid) {
      EXPECT_EQ(yb.gps_W_m, someTruth().antenna_W_m);
    }
    EXPECT_NE(ya.u1_mps, yb.u1_mps);
    EXPECT_EQ(ya.delta_rad, yb.delta_rad);
    EXPECT_EQ(ya.u2_radps, yb.u2_radps);
  }
}

TEST(SensorSuiteTest, AFaultActsOnItsOwnSensor) {
  SensorSuiteOptions o;
  o.noise = false;
  o.wheel_speed_fault.bias = 0.3;
  o.wheel_speed_fault.scale = 2.0;
  SensorSuite suite(o, 1, "sensors.gps.core");
  const Measurement y = suite.measure(someTruth(), 0.0, 0.2);
  EXPECT_DOUBLE_EQ(y.u1_mps, 2.0 * 1.5 + 0.3);
  EXPECT_EQ(y.delta_rad, 0.2);
}

}  // namespace
}  // namespace ft
