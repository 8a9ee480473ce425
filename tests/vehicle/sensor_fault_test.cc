// Faults of the actuation sensors (vehicle/sensor_fault.h), alone and inside both plants.

#include "vehicle/sensor_fault.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "terrain/terrain.h"
#include "vehicle/bullet_tractor.h"
#include "vehicle/kinematic_plant.h"

namespace ft {
namespace {

TEST(ScalarSensorFault, DefaultsPassTheReadingThroughUnchanged) {
  ScalarSensorFault f;
  for (int k = 0; k < 50; ++k) {
    const double truth = 0.1 * k - 2.0, noise = 0.01 * std::sin(k);
    EXPECT_EQ(f.read(0.2 * k, truth, noise), truth + noise);
  }
}

TEST(ScalarSensorFault, CalibrationErrorIsGainOnTheTruthPlusOffset) {
  ScalarSensorFaultOptions o;
  o.bias = 0.05;
  o.scale = 1.1;
  ScalarSensorFault f(o);
  EXPECT_DOUBLE_EQ(f.read(0.0, 2.0, 0.0), 1.1 * 2.0 + 0.05);
  EXPECT_DOUBLE_EQ(f.read(0.2, -1.0, 0.3), -1.1 + 0.05 + 0.3);
}

TEST(ScalarSensorFault, StaleWindowHoldsTheLastReadingAndItsTimeStamp) {
  ScalarSensorFaultOptions o;
  o.stale_start_s = 1.0;
  o.stale_duration_s = 0.6;  // the samples at 1.0, 1.2 and 1.4 s
  ScalarSensorFault f(o);
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.2 * k;
    const double r = f.read(t, static_cast<double>(k), 0.0);
    const bool stale = k >= 5 && k <= 7;
    EXPECT_EQ(r, stale ? 4.0 : static_cast<double>(k)) << t;
    EXPECT_DOUBLE_EQ(f.stamp_s(), stale ? 0.8 : t) << t;
  }
}

TEST(ScalarSensorFault, NonFiniteWindowReadsNanOrInfinityWithAFreshStamp) {
  ScalarSensorFaultOptions o;
  o.nonfinite_start_s = 1.0;
  o.nonfinite_duration_s = 0.4;
  ScalarSensorFault f(o);
  for (int k = 0; k <= 10; ++k) {
    const double r = f.read(0.2 * k, 1.0, 0.0);
    EXPECT_EQ(std::isnan(r), k == 5 || k == 6) << k;
    EXPECT_DOUBLE_EQ(f.stamp_s(), 0.2 * k);
  }
  o.nonfinite_inf = true;
  ScalarSensorFault g(o);
  g.read(0.8, 1.0, 0.0);
  EXPECT_TRUE(std::isinf(g.read(1.0, 1.0, 0.0)));
}

TEST(ScalarSensorFault, StuckWindowHoldsItsFirstReadingAndThenReleases) {
  ScalarSensorFaultOptions o;
  o.stuck_start_s = 1.0;
  o.stuck_duration_s = 0.6;  // the samples at 1.0, 1.2 and 1.4 s
  ScalarSensorFault f(o);
  std::vector<double> readings;
  for (int k = 0; k <= 10; ++k) readings.push_back(f.read(0.2 * k, static_cast<double>(k), 0.0));
  for (int k = 0; k <= 10; ++k) {
    const double expected = (k >= 5 && k <= 7) ? 5.0 : static_cast<double>(k);
    EXPECT_EQ(readings[static_cast<std::size_t>(k)], expected) << "sample " << k;
  }
}

TEST(ScalarSensorFault, StuckFromTheFirstSampleHoldsThatReading) {
  ScalarSensorFaultOptions o;
  o.stuck_start_s = 0.0;
  o.stuck_duration_s = 0.5;
  ScalarSensorFault f(o);
  EXPECT_EQ(f.read(0.0, 3.0, 0.0), 3.0);
  EXPECT_EQ(f.read(0.2, 4.0, 0.0), 3.0);
  EXPECT_EQ(f.read(0.4, 5.0, 0.0), 3.0);
  EXPECT_EQ(f.read(0.6, 6.0, 0.0), 6.0);
}

TEST(ScalarSensorFault, KinematicPlantReportsItsFaultySensors) {
  KinematicPlantOptions o;
  o.sensors.noise = false;
  o.sensors.steer_angle_fault.bias = 0.03;
  o.sensors.wheel_speed_fault.scale = 0.9;
  o.sensors.steer_rate_fault.stuck_start_s = 1.0;
  o.sensors.steer_rate_fault.stuck_duration_s = 1.0;
  KinematicPlant p(o, StateVec(0, 0, 0, 0.1), 1);
  const double dt = 1e-3;
  double stuck_at = std::nan("");
  for (int k = 0; k < 15; ++k) {  // samples every 0.2 s; steering rate changes every sample
    const Measurement y = p.sample();
    const Truth t = p.truth();
    EXPECT_NEAR(y.delta_rad, t.x(Ix::delta) + 0.03, 1e-12) << "sample " << k;
    EXPECT_NEAR(y.u1_mps, 0.9 * t.u1_mps, 1e-12) << "sample " << k;
    if (k == 5) stuck_at = y.u2_radps;  // the window's first sample, at 1.0 s: still live
    if (k > 5 && k < 10) {
      EXPECT_EQ(y.u2_radps, stuck_at) << "sample " << k;
      EXPECT_GT(std::abs(t.u2_radps - stuck_at), 0.005) << "sample " << k;
    } else {
      EXPECT_NEAR(y.u2_radps, t.u2_radps, 1e-12) << "sample " << k;
    }
    p.actuate(Command{1.5, 0.01 * k});
    for (int i = 0; i < 200; ++i) p.step(dt);
  }
}

TEST(ScalarSensorFault, BulletTractorReportsItsFaultySensors) {
  TerrainOptions field;
  field.size_x_m = 30.0;
  field.size_y_m = 30.0;
  const Terrain terrain(field);
  TractorOptions o;
  o.sensors.noise = false;
  o.sensors.steer_angle_fault.bias = -0.02;
  o.sensors.wheel_speed_fault.bias = 0.3;
  o.sensors.wheel_speed_fault.stuck_start_s = 1.0;
  o.sensors.wheel_speed_fault.stuck_duration_s = 1.0;
  BulletTractor p(o, terrain, StateVec(0, 0, 0, 0), 3);
  double stuck_at = std::nan("");
  for (int k = 0; k < 15; ++k) {
    const Measurement y = p.sample();
    const Truth t = p.truth();
    EXPECT_NEAR(y.delta_rad, t.x(Ix::delta) - 0.02, 1e-12) << "sample " << k;
    if (k == 5) stuck_at = y.u1_mps;
    if (k >= 5 && k < 10) {
      EXPECT_EQ(y.u1_mps, stuck_at) << "sample " << k;
    } else {
      EXPECT_NEAR(y.u1_mps, t.u1_mps + 0.3, 1e-12) << "sample " << k;
    }
    for (int i = 0; i < 200; ++i) {
      if (i % 5 == 0) p.actuate(Command{0.3 * k, 0.05, false});  // the 5 ms actuation ticks
      p.step(1e-3);
    }
  }
  // The tractor accelerated through the window, so a stuck reading differs from the truth.
  EXPECT_GT(std::abs(p.truth().u1_mps + 0.3 - stuck_at), 0.5);
}

}  // namespace
}  // namespace ft
