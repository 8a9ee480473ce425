#include "vehicle/bullet_chassis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "terrain/terrain.h"
#include "tests/vehicle/flat_field.h"

namespace ft {
namespace {

bool sameBits(const ChassisState& a, const ChassisState& b) {
  return std::memcmp(a.R_WB.data(), b.R_WB.data(), sizeof(double) * 9) == 0 &&
         std::memcmp(a.p_W.data(), b.p_W.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.v_W.data(), b.v_W.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.w_W.data(), b.w_W.data(), sizeof(double) * 3) == 0;
}

// The free step is the world's step without the parts that cannot touch a body clear of the
// ground. A box dropped on a bumpy slope, left to settle, lifted off and dropped again, with a
// torque that keeps it turning, goes from one route to the other and back (free fall, the gate
// opening, contact, lift-off, the gate shutting); beside a twin that takes the world's whole
// step on every tick, its pose and velocities keep the same bits on every tick.
TEST(BulletChassis, TheFreeStepGivesTheBitsOfTheWorldsStep) {
  TerrainOptions to = flatField();
  to.slope = 0.10;
  to.bump_rms_m = 0.05;
  const Terrain terrain(to);
  ChassisMass mass;
  mass.inertia_B_kgm2 = Eigen::Vector3d(300.0, 600.0, 700.0);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d p(1.0, -0.5, terrain.height(1.0, -0.5) + 1.2);
  BulletChassis free_stepped(terrain, TerrainCollisionOptions{}, ChassisBox{}, mass, R, p);
  BulletChassis world_stepped(terrain, TerrainCollisionOptions{}, ChassisBox{}, mass, R, p);
  world_stepped.setFreeSteps(false);
  const double dt = 0.001, weight = mass.mass_kg * mass.gravity_mps2;
  int touching = 0, airborne = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * dt;
    // Dropped, settled on the ground, lifted off between 1.5 and 2.1 s, then dropped again.
    const double lift = (t > 1.5 && t < 2.1) ? 1.6 * weight : 0.0;
    const Eigen::Vector3d force(50.0 * std::sin(3.0 * t), 0.0, lift);
    const Eigen::Vector3d torque(40.0 * std::sin(5.0 * t), 30.0 * std::cos(4.0 * t), 20.0);
    free_stepped.advance(force, torque, dt);
    world_stepped.advance(force, torque, dt);
    ASSERT_TRUE(sameBits(free_stepped.state(), world_stepped.state())) << "tick " << k;
    const double clearance = free_stepped.clearance_m();
    touching += clearance < 0.02;
    airborne += clearance > 0.1;
  }
  EXPECT_GT(touching, 500);
  EXPECT_GT(airborne, 500);
  EXPECT_GT(free_stepped.stepCounts().free, 500);
  EXPECT_GT(free_stepped.stepCounts().world, 500);
  EXPECT_EQ(world_stepped.stepCounts().free, 0);
}

}  // namespace
}  // namespace ft
