#include "vehicle/driveline.h"

#include <gtest/gtest.h>

namespace ft {
namespace {

constexpr double kTol = 1e-9;

// Four wheels rolling at 4 m/s on a firm contact, so that each has a linear spin response.
std::array<WheelStep, 4> rollingWheels() {
  std::array<WheelStep, 4> steps;
  for (int i = 0; i < 4; ++i) {
    const TireOptions tire = i < kRL ? frontTire() : rearTire();
    WheelContact c;
    c.vx_mps = 4.0;
    c.rolling_radius_m = tire.radius_m;
    c.load_n = 2000.0;
    c.fmax_n = 2000.0;
    c.length_over_modulus = 5.0;
    WheelState s;
    s.omega_radps = 4.0 / tire.radius_m;
    steps[i].begin(tire, 0.01, s, c, 0.001);
  }
  return steps;
}

TEST(DrivelineTest, OpenRearDifferentialSplitsTheTorqueEqually) {
  const Driveline d(DrivelineOptions{}, frontTire().radius_m, rearTire().radius_m);
  const std::array<WheelStep, 4> w = rollingWheels();
  const std::array<double, 4> omega = d.spins_radps(w, 300.0, false);
  for (int i = kRL; i <= kRR; ++i) {
    EXPECT_NEAR((omega[i] - w[i].freeOmega()) / w[i].torqueGain(), 150.0, kTol);
  }
  EXPECT_EQ(omega[kFL], w[kFL].freeOmega());
  EXPECT_EQ(omega[kFR], w[kFR].freeOmega());
}

TEST(DrivelineTest, BrakeLocksTheDrivenWheels) {
  const Driveline d(DrivelineOptions{}, frontTire().radius_m, rearTire().radius_m);
  const std::array<double, 4> omega = d.spins_radps(rollingWheels(), 300.0, true);
  EXPECT_EQ(omega[kRL], 0.0);
  EXPECT_EQ(omega[kRR], 0.0);
  EXPECT_GT(omega[kFL], 0.0);
}

TEST(DrivelineTest, FourWheelDriveTiesTheCarriersWithLeadAndKeepsThePower) {
  DrivelineOptions o;
  o.four_wheel_drive = true;
  const double r_f = frontTire().radius_m, r_r = rearTire().radius_m;
  const Driveline d(o, r_f, r_r);
  const std::array<WheelStep, 4> w = rollingWheels();
  const double torque = 400.0;
  const std::array<double, 4> omega = d.spins_radps(w, torque, false);
  const double n = (1.0 + o.front_lead) * r_r / r_f;
  const double carrier_f = 0.5 * (omega[kFL] + omega[kFR]);
  const double carrier_r = 0.5 * (omega[kRL] + omega[kRR]);
  EXPECT_NEAR(carrier_f, n * carrier_r, 1e-9);
  double t_f = 0.0, t_r = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double t = (omega[i] - w[i].freeOmega()) / w[i].torqueGain();
    (i < kRL ? t_f : t_r) += t;
  }
  EXPECT_NEAR(t_r + n * t_f, torque, 1e-6);
}

// The ideal wheel-speed loop: each driven carrier exactly at its target, both wheels of an axle
// with the same torque (an open differential), the undriven wheels free.
TEST(DrivelineTest, IdealSpeedLoopPutsTheCarriersAtTheTarget) {
  const double r_f = frontTire().radius_m, r_r = rearTire().radius_m;
  const std::array<WheelStep, 4> w = rollingWheels();
  const double target = 5.0 / r_r;
  const std::array<double, 4> rear =
      Driveline(DrivelineOptions{}, r_f, r_r).spinsAtCarrierSpeed_radps(w, target);
  EXPECT_NEAR(0.5 * (rear[kRL] + rear[kRR]), target, kTol);
  EXPECT_NEAR((rear[kRL] - w[kRL].freeOmega()) / w[kRL].torqueGain(),
              (rear[kRR] - w[kRR].freeOmega()) / w[kRR].torqueGain(), 1e-6);
  EXPECT_EQ(rear[kFL], w[kFL].freeOmega());

  DrivelineOptions o;
  o.four_wheel_drive = true;
  const std::array<double, 4> all = Driveline(o, r_f, r_r).spinsAtCarrierSpeed_radps(w, target);
  const double n = (1.0 + o.front_lead) * r_r / r_f;
  EXPECT_NEAR(0.5 * (all[kRL] + all[kRR]), target, kTol);
  EXPECT_NEAR(0.5 * (all[kFL] + all[kFR]), n * target, kTol);
}

}  // namespace
}  // namespace ft
