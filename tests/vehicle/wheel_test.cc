#include "vehicle/wheel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/vehicle/flat_field.h"

namespace ft {
namespace {

TEST(WheelTest, EnvelopeIsExactOnFlatGround) {
  const Terrain t(flatField());
  const ContactArc arc(0.41, 7, 0.45, 0.003);
  const ContactArc::Ground g = arc.ground(t, Eigen::Vector3d(0.3, -0.2, 0.4), {1.0, 0.0});
  EXPECT_NEAR(g.nadir_z_m, 0.0, 1e-9);
  EXPECT_NEAR((g.normal_W - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-9);
}

// On an incline a rigid circle touches where its radius is normal to the plane: the hub stands
// r / cos(theta) above the ground under it, i.e. the nadir ground lies r (1/cos - 1) higher.
TEST(WheelTest, EnvelopeOnAnInclineMatchesTheRigidCircle) {
  TerrainOptions o = flatField();
  o.slope = 0.2;
  const Terrain t(o);
  const double r = 0.41;
  const ContactArc arc(r, 15, 0.45, 0.0005);
  const ContactArc::Ground g = arc.ground(t, Eigen::Vector3d(0.0, 0.0, 1.0), {1.0, 0.0});
  const double expected = r * (std::sqrt(1.0 + 0.2 * 0.2) - 1.0);
  EXPECT_NEAR(g.nadir_z_m, expected, 1.5e-3);
  EXPECT_NEAR(g.normal_W.x() / g.normal_W.z(), -0.2, 1e-6);
}

// Bumps shorter than the sampled arc (2 x 0.18 m) are bridged: the envelope rides on their
// crests, never dipping into the hollows between them, and so varies less than the ground does.
TEST(WheelTest, EnvelopeBridgesShortBumps) {
  TerrainOptions o = flatField();
  o.cell_m = 0.02;
  o.bump_rms_m = 0.01;
  o.wavelength_min_m = 0.2;
  o.wavelength_max_m = 0.3;
  const Terrain t(o);
  const ContactArc arc(0.41, 15, 0.45, 0.003);
  double g_sum = 0.0, g2 = 0.0, e_sum = 0.0, e2 = 0.0;
  const int n = 600;
  for (int k = 0; k < n; ++k) {
    const double x = -3.0 + 0.01 * k;
    const double g = t.height(x, 0.5);
    const double e = arc.ground(t, Eigen::Vector3d(x, 0.5, 1.0), {1.0, 0.0}).nadir_z_m;
    EXPECT_GT(e, g - 4e-3);  // within the soft-max smoothing on a sharp crest
    g_sum += g;
    g2 += g * g;
    e_sum += e;
    e2 += e * e;
  }
  const double g_std = std::sqrt(g2 / n - (g_sum / n) * (g_sum / n));
  const double e_std = std::sqrt(e2 / n - (e_sum / n) * (e_sum / n));
  EXPECT_LT(e_std, 0.9 * g_std) << e_std / g_std;
  EXPECT_GT(e_sum / n, g_sum / n + 0.3 * g_std);
}

WheelContact contactOn(SoilType soil_type, double vx, double load) {
  const SoilParams soil = soilPreset(soil_type);
  ShearPatch patch;
  patch.normal_load_n = load;
  WheelContact c;
  c.vx_mps = vx;
  c.rolling_radius_m = 0.4;
  c.load_n = load;
  c.fmax_n = shearCapacity(soil, patch);
  c.length_over_modulus = patch.length_m / soil.shear_modulus_m;
  return c;
}

// A free wheel dragged at constant speed spins up to rolling, v = omega r, without overshoot
// limit cycles, at 1 kHz and at a coarse 20 ms step alike (the implicit step's point).
TEST(WheelTest, FreeWheelSpinsUpToRollingAtAnyStep) {
  const TireOptions tire = rearTire();
  for (double dt : {0.001, 0.02}) {
    WheelState s;
    const WheelContact c = contactOn(SoilType::kWetGrass, 2.0, 2500.0);
    double last_fx = 0.0;
    for (int k = 0; k < static_cast<int>(5.0 / dt); ++k) {
      WheelStep step;
      step.begin(tire, 0.01, s, c, dt);
      double fx, fy;
      step.end(step.freeOmega(), s, fx, fy);
      last_fx = fx;
    }
    EXPECT_NEAR(s.omega_radps * 0.4, 2.0, 1e-6) << "dt = " << dt;
    EXPECT_NEAR(last_fx, 0.0, 1e-3);
  }
}

// A driven wheel at constant torque settles where the shear force balances the torque.
TEST(WheelTest, DrivenWheelSettlesOnTheShearCurve) {
  const TireOptions tire = rearTire();
  WheelState s;
  s.omega_radps = 1.5 / 0.4;
  const WheelContact c = contactOn(SoilType::kDryGrass, 1.5, 2500.0);
  const double torque = 200.0;
  double fx = 0.0, fy = 0.0;
  for (int k = 0; k < 5000; ++k) {
    WheelStep step;
    step.begin(tire, 0.01, s, c, 0.001);
    step.end(step.freeOmega() + step.torqueGain() * torque, s, fx, fy);
  }
  EXPECT_NEAR(fx * 0.4, torque, 1e-3);
  EXPECT_GT(s.slip_x, 0.0);
  EXPECT_NEAR(1.0 - 1.5 / (s.omega_radps * 0.4), s.slip_x, 1e-6);
}

// At rest with no torque nothing moves: the slip denominator's floor keeps it stable.
TEST(WheelTest, WheelAtRestStaysAtRest) {
  const TireOptions tire = rearTire();
  WheelState s;
  const WheelContact c = contactOn(SoilType::kHard, 0.0, 2500.0);
  for (int k = 0; k < 2000; ++k) {
    WheelStep step;
    step.begin(tire, 0.01, s, c, 0.001);
    double fx, fy;
    step.end(step.freeOmega(), s, fx, fy);
    ASSERT_EQ(fx, 0.0);
  }
  EXPECT_EQ(s.omega_radps, 0.0);
}

}  // namespace
}  // namespace ft
