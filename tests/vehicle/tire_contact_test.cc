#include "vehicle/tire_contact.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/vehicle/flat_field.h"

namespace ft {
namespace {

constexpr double kTol = 1e-9;

TireContact rearContact() {
  const TireOptions tire = rearTire();
  return TireContact(tire, TireContactNumerics{}, ContactArc(tire.radius_m, 7, 0.45, 0.003),
                     2500.0);
}

TireContactState contactAtHubHeight(const Terrain& t, double hub_z_m) {
  const TireContact tire = rearContact();
  const Eigen::Vector3d hub(1.0, -0.5, hub_z_m), heading = Eigen::Vector3d::UnitX();
  const ContactArc::Ground g = tire.ground(t, hub, heading);
  const SoilParams& soil = t.soilParams(g.soil);
  TireContactState c;
  tire.contact(g, soil, std::tan(soil.friction_angle_rad), hub, heading, CarrierMotion{},
               WheelState{}, c);
  return c;
}

TEST(TireContactTest, AtRestOnFlatGroundTheSpringCarriesTheLoad) {
  const Terrain t(flatField());
  const double r = rearTire().radius_m, k = rearTire().radial_stiffness_npm, d = 0.02;
  const TireContactState c = contactAtHubHeight(t, r - d);
  EXPECT_NEAR(c.deflection_m, d, kTol);
  EXPECT_NEAR(c.load_n, k * d, 1e-6);
  EXPECT_NEAR(c.wheel.rolling_radius_m, r - d / 3.0, kTol);
  EXPECT_NEAR(c.p_W_contact.z(), 0.0, kTol);
  EXPECT_NEAR((c.e_W_forward - Eigen::Vector3d::UnitX()).norm(), 0.0, kTol);
  EXPECT_NEAR((c.e_W_left - Eigen::Vector3d::UnitY()).norm(), 0.0, kTol);
  EXPECT_EQ(c.rolling_resistance_n, 0.0);
}

TEST(TireContactTest, OffTheGroundTheTireCarriesNothing) {
  const Terrain t(flatField());
  const TireContactState c = contactAtHubHeight(t, rearTire().radius_m + 0.05);
  EXPECT_EQ(c.load_n, 0.0);
  EXPECT_EQ(c.deflection_m, 0.0);
  EXPECT_EQ(c.force_W(0.0, 0.0), Eigen::Vector3d::Zero());
}

TEST(TireContactTest, TheBumpStopAddsItsStiffnessBeyondItsDeflection) {
  const Terrain t(flatField());
  const TireOptions tire = rearTire();
  const double d = tire.bump_stop_deflection_m + 0.01;
  const TireContactState c = contactAtHubHeight(t, tire.radius_m - d);
  EXPECT_NEAR(c.load_n, tire.radial_stiffness_npm * d + tire.bump_stop_stiffness_npm * 0.01, 1e-6);
  EXPECT_NEAR(
      rearContact().springEnergy_j(d),
      0.5 * tire.radial_stiffness_npm * d * d + 0.5 * tire.bump_stop_stiffness_npm * 0.01 * 0.01,
      1e-9);
}

}  // namespace
}  // namespace ft
