#include "vehicle/tractor_geometry.h"

#include <gtest/gtest.h>

namespace ft {
namespace {

constexpr double kTol = 1e-9;

TEST(TractorGeometryTest, StaticLoadsCarryTheWeightAndBalanceAboutTheCentreOfMass) {
  const TractorOptions o;
  const TractorGeometry g = tractorGeometry(o);
  double total = 0.0;
  for (double w : g.static_load_n) total += w;
  EXPECT_NEAR(total, o.mass_kg * o.gravity_mps2, 1e-6);
  const double front = g.static_load_n[kFL] + g.static_load_n[kFR];
  const double rear = g.static_load_n[kRL] + g.static_load_n[kRR];
  // Moments about the centre of mass: front (l - a) = rear a.
  EXPECT_NEAR(front * (o.wheelbase_m - o.cg_ahead_of_rear_axle_m), rear * o.cg_ahead_of_rear_axle_m,
              1e-6);
}

TEST(TractorGeometryTest, AtRestTheHubsStandAtTheirLoadedRadiiAboveTheGround) {
  const TractorOptions o;
  const TractorGeometry g = tractorGeometry(o);
  const double ground_z_B = -o.cg_height_m;
  EXPECT_NEAR(g.p_B_rear_axle.z() - ground_z_B, o.rear.radius_m - g.static_deflection_rear_m, kTol);
  EXPECT_NEAR(g.p_B_pivot.z() - o.pivot_above_front_hub_m - ground_z_B,
              o.front.radius_m - g.static_deflection_front_m, kTol);
  EXPECT_NEAR(g.p_B_pivot.x() - g.p_B_rear_axle.x(), o.wheelbase_m, kTol);
  EXPECT_NEAR(g.p_B_antenna.z() - ground_z_B, o.antenna_height_m, kTol);
  EXPECT_NEAR(g.p_B_rear_axle.x() - g.p_B_antenna.x(), o.antenna_offset_m, kTol);
  EXPECT_NEAR(g.box.z_lo_m - ground_z_B, o.chassis_box.clearance_m, kTol);
  EXPECT_NEAR(g.p_B_rear_left_hub.y() - g.p_B_rear_right_hub.y(), o.track_rear_m, kTol);
}

}  // namespace
}  // namespace ft
