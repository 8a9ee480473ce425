#include "vehicle/kinematic_plant.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

constexpr double kDt = 1e-3;

void drive(KinematicPlant& p, const Command& c, double seconds) {
  p.actuate(c);
  const long n = std::lround(seconds / kDt);
  for (long i = 0; i < n; ++i) p.step(kDt);
}

TEST(KinematicPlant, StraightRunCoversKappaTimesWheelSpeedTimesTime) {
  KinematicPlantOptions o;
  o.kappa = 0.9;
  o.sensors.noise = false;
  KinematicPlant p(o, StateVec(0, 0, 0, 0), 1);
  drive(p, Command{1.5, 0.0}, 10.0);
  p.sample();
  EXPECT_NEAR(p.truth().x(Ix::x), 0.9 * 1.5 * 10.0, 1e-9);
  EXPECT_NEAR(p.truth().x(Ix::y), 0.0, 1e-12);
}

TEST(KinematicPlant, FixedSteeringDrivesACircleOfRadiusLOverTanMuDelta) {
  KinematicPlantOptions o;
  o.mu = 0.8;
  KinematicPlant p(o, StateVec(0, 0, 0, 0.4), 1);
  const double R = 1.4 / std::tan(0.8 * 0.4);
  const double t = std::lround(2 * M_PI * R / kDt) * kDt;  // about one lap at 1 m/s
  drive(p, Command{1.0, 0.0}, t);
  p.sample();
  EXPECT_NEAR(p.truth().x(Ix::x), R * std::sin(t / R), 1e-9);
  EXPECT_NEAR(p.truth().x(Ix::y), R * (1 - std::cos(t / R)), 1e-9);
}

TEST(KinematicPlant, NoiseFreeSensorsReadEquationSix) {
  KinematicPlantOptions o;
  o.sensors.noise = false;
  KinematicPlant p(o, StateVec(1, 2, 0.5, 0.0), 1);
  drive(p, Command{1.0, 0.1}, 0.2);
  const Measurement y = p.sample();
  const StateVec x = p.truth().x;
  EXPECT_NEAR(y.gps_W_m(0), x(Ix::x) - 0.4 * std::cos(x(Ix::beta)), 1e-15);
  EXPECT_NEAR(y.gps_W_m(1), x(Ix::y) - 0.4 * std::sin(x(Ix::beta)), 1e-15);
  EXPECT_EQ(y.delta_rad, x(Ix::delta));
  EXPECT_NEAR(y.u1_mps, 1.0, 1e-12);
  EXPECT_NEAR(y.u2_radps, 0.1, 1e-12);
  EXPECT_TRUE(y.gps_valid);
}

TEST(KinematicPlant, GpsNoiseHasTheConfiguredSigma) {
  KinematicPlantOptions o;
  KinematicPlant p(o, StateVec(0, 0, 0, 0), 5);
  const int n = 20000;
  double s2 = 0;
  for (int k = 0; k < n; ++k) {
    const Measurement y = p.sample();
    s2 += (y.gps_W_m(0) + 0.4) * (y.gps_W_m(0) + 0.4);
  }
  EXPECT_NEAR(std::sqrt(s2 / n), 0.03, 0.03 * 0.03);
}

TEST(KinematicPlant, DropoutWindowIsFlaggedInvalid) {
  KinematicPlantOptions o;
  o.sensors.gps.dropout_start_s = 1.0;
  o.sensors.gps.dropout_duration_s = 3.0;
  KinematicPlant p(o, StateVec(0, 0, 0, 0), 1);
  for (int k = 0; k <= 30; ++k) {
    const Measurement y = p.sample();
    const double t = 0.2 * k;
    EXPECT_EQ(y.gps_valid, !(t >= 1.0 - 1e-9 && t < 4.0 - 1e-9)) << t;
    drive(p, Command{1.0, 0.0}, 0.2);
  }
}

TEST(KinematicPlant, SameSeedSameMeasurements) {
  KinematicPlantOptions o;
  KinematicPlant a(o, StateVec(0, 0, 0, 0), 9), b(o, StateVec(0, 0, 0, 0), 9);
  for (int k = 0; k < 50; ++k) {
    const Measurement ya = a.sample(), yb = b.sample();
    EXPECT_EQ(ya.gps_W_m(0), yb.gps_W_m(0));
    EXPECT_EQ(ya.u1_mps, yb.u1_mps);
  }
}

}  // namespace
}  // namespace ft
