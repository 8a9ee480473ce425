#include "terrain/terrain_collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace ft {
namespace {

TerrainOptions smallField() {
  TerrainOptions o;
  o.size_x_m = 20.0;
  o.size_y_m = 16.0;
  o.centre_x_m = 3.0;
  o.centre_y_m = -2.0;
  return o;
}

/// A collision world holding just the ground, for ray tests.
struct GroundWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
};

double rayHeight(btCollisionWorld& world, double x_L, double y_L) {
  const btVector3 from(static_cast<btScalar>(x_L), static_cast<btScalar>(y_L), 10.0f);
  const btVector3 to(static_cast<btScalar>(x_L), static_cast<btScalar>(y_L), -10.0f);
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  world.rayTest(from, to, cb);
  EXPECT_TRUE(cb.hasHit());
  return cb.m_hitPointWorld.z();
}

// At the grid nodes the Bullet shape and the bilinear query agree to float resolution: the shape's
// origin sits at the centre of its height range and the world origin at the field's centre.
TEST(TerrainCollisionTest, ShapeMatchesTheQueryAtGridNodes) {
  const Terrain terrain(smallField());
  TerrainCollision ground(terrain, {1, EdgeHandling::kNone, 0.6});
  GroundWorld w;
  w.world.addCollisionObject(ground.object());
  const Eigen::Vector3d o = terrain.origin();
  for (int j : {3, 40, 151}) {
    for (int i : {5, 100, 188}) {
      const double x = terrain.x0_m() + i * 0.1, y = terrain.y0_m() + j * 0.1;
      EXPECT_NEAR(rayHeight(w.world, x - o.x(), y - o.y()), terrain.height(x, y), 2e-5);
    }
  }
}

TEST(TerrainCollisionTest, StridedShapeMatchesAtItsNodesAndOnASlope) {
  TerrainOptions opt = smallField();
  opt.bump_rms_m = 0.0;
  opt.slope = 0.1;
  const Terrain terrain(opt);
  TerrainCollision ground(terrain, {3, EdgeHandling::kTriangleInfo, 0.6});
  EXPECT_NEAR(ground.spacing_m(), 0.3, 1e-12);
  GroundWorld w;
  w.world.addCollisionObject(ground.object());
  const Eigen::Vector3d o = terrain.origin();
  for (double x : {-4.0, 0.05, 3.0, 9.3}) {
    EXPECT_NEAR(rayHeight(w.world, x - o.x(), 1.0), terrain.height(x, o.y() + 1.0), 1e-4);
  }
}

class EdgeHandlingTest : public ::testing::TestWithParam<EdgeHandling> {};

// A box dropped on the field comes to rest on it, neither sinking through nor catching on edges.
TEST_P(EdgeHandlingTest, BoxRestsOnTheSurface) {
  const Terrain terrain(smallField());
  TerrainCollision ground(terrain, {2, GetParam(), 0.6});
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81f));
  world.addCollisionObject(ground.object());
  btBoxShape box(btVector3(0.5f, 0.3f, 0.2f));
  btVector3 inertia;
  box.calculateLocalInertia(100.0f, inertia);
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(0.0f, 0.0f, 1.0f));
  btDefaultMotionState motion(t);
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(100.0f, &motion, &box, inertia));
  body.setActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  for (int k = 0; k < 3000; ++k) world.stepSimulation(1.0f / 1000.0f, 0);
  const btVector3 p = body.getWorldTransform().getOrigin();
  const Eigen::Vector3d o = terrain.origin();
  const double ground_z = terrain.height(p.x() + o.x(), p.y() + o.y());
  EXPECT_GT(p.z() - ground_z, 0.1);
  EXPECT_LT(p.z() - ground_z, 0.35);
  EXPECT_LT(body.getLinearVelocity().length(), 0.05);
  world.removeRigidBody(&body);
  world.removeCollisionObject(ground.object());
}

INSTANTIATE_TEST_SUITE_P(AllModes, EdgeHandlingTest,
                         ::testing::Values(EdgeHandling::kNone, EdgeHandling::kSmoothNormal,
                                           EdgeHandling::kTriangleInfo));

// A box sliding over a flat grid keeps sliding straight: with the edges handled, contacts at
// triangle edges do not kick it sideways or up.
TEST(TerrainCollisionTest, BoxSlidesOverFlatGridWithoutCatchingOnEdges) {
  TerrainOptions opt = smallField();
  opt.bump_rms_m = 0.0;
  const Terrain terrain(opt);
  TerrainCollision ground(terrain, {2, EdgeHandling::kSmoothNormal, 0.0});
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81f));
  world.addCollisionObject(ground.object());
  btBoxShape box(btVector3(0.5f, 0.3f, 0.2f));
  btVector3 inertia;
  box.calculateLocalInertia(100.0f, inertia);
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(-5.0f, 0.0f, 0.2f));
  btDefaultMotionState motion(t);
  btRigidBody body(btRigidBody::btRigidBodyConstructionInfo(100.0f, &motion, &box, inertia));
  body.setActivationState(DISABLE_DEACTIVATION);
  body.setFriction(0.0f);
  world.addRigidBody(&body);
  body.setLinearVelocity(btVector3(3.0f, 0.0f, 0.0f));
  double max_vz = 0.0;
  for (int k = 0; k < 2000; ++k) {
    world.stepSimulation(1.0f / 1000.0f, 0);
    if (k > 200) max_vz = std::max(max_vz, std::abs<double>(body.getLinearVelocity().z()));
  }
  EXPECT_NEAR(body.getLinearVelocity().x(), 3.0, 0.05);
  EXPECT_LT(std::abs(body.getLinearVelocity().y()), 0.01);
  EXPECT_LT(max_vz, 0.05);
  world.removeRigidBody(&body);
  world.removeCollisionObject(ground.object());
}

// The chassis' narrowphase gate relies on maxHeightAbovePlaneOver() never being below the
// shape's height above the field's plane over the rectangle: checked against a brute-force
// maximum over the strided grid vertices, on random rectangles in, across and off the field, on
// a level field and on one sloped both ways; and it is not loose by more than its blocks.
class MaxHeightAbovePlane : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(MaxHeightAbovePlane, BoundsTheShapeFromAboveAndStaysTight) {
  TerrainOptions to = smallField();
  to.slope = GetParam().first;
  to.side_slope = GetParam().second;
  const Terrain terrain(to);
  TerrainCollisionOptions o;
  o.stride = 4;
  const TerrainCollision ground(terrain, o);
  const double sp = ground.spacing_m();
  const HeightGrid& fine = terrain.heights();
  // Maximum over the grid vertices within the rectangle grown by `grow` [m].
  auto brute = [&](double x_lo, double y_lo, double x_hi, double y_hi, double grow) {
    double m = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < ground.rows(); ++j) {
      const double y = terrain.y0_m() + j * sp;
      if (y < y_lo - grow || y > y_hi + grow) continue;
      for (int i = 0; i < ground.cols(); ++i) {
        const double x = terrain.x0_m() + i * sp;
        if (x < x_lo - grow || x > x_hi + grow) continue;
        const std::size_t k =
            static_cast<std::size_t>(j * o.stride) * terrain.cols() + i * o.stride;
        m = std::max(m, static_cast<double>(fine[k]) - ground.planeHeight(x, y));
      }
    }
    return m;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(terrain.x0_m() - 3.0,
                                            terrain.x0_m() + (ground.cols() - 1) * sp + 3.0);
  std::uniform_real_distribution<double> uy(terrain.y0_m() - 3.0,
                                            terrain.y0_m() + (ground.rows() - 1) * sp + 3.0);
  std::uniform_real_distribution<double> size(0.0, 4.0);
  int inside = 0;
  for (int n = 0; n < 2000; ++n) {
    const double x_lo = ux(rng), y_lo = uy(rng);
    const double x_hi = x_lo + size(rng), y_hi = y_lo + size(rng);
    const double got = ground.maxHeightAbovePlaneOver(x_lo, y_lo, x_hi, y_hi);
    // Every vertex of a cell that the rectangle touches lies within one spacing of it, so where
    // no vertex does, the rectangle misses the grid.
    const double lower = brute(x_lo, y_lo, x_hi, y_hi, sp);
    if (std::isinf(lower)) {
      EXPECT_TRUE(std::isinf(got) && got < 0.0) << "rectangle " << n << " misses the grid";
      continue;
    }
    ++inside;
    EXPECT_GE(got, lower) << "rectangle " << n;
    // Blocks of two cells reach at most two spacings beyond the grown rectangle.
    EXPECT_LE(got, brute(x_lo, y_lo, x_hi, y_hi, 3.0 * sp + 1e-9)) << "rectangle " << n;
  }
  EXPECT_GT(inside, 1000);  // most rectangles meet the grid (1457 with this seed)
}

INSTANTIATE_TEST_SUITE_P(LevelAndSloped, MaxHeightAbovePlane,
                         ::testing::Values(std::make_pair(0.0, 0.0), std::make_pair(0.12, -0.08)));

// On a slope the bound above the plane is as tight as on the level: over a tractor-sized
// rectangle it exceeds the shape's highest point above the plane by about the bumps alone, where
// the absolute maximum of the heights would carry the slope's rise across the rectangle.
TEST(TerrainCollisionTest, TheBoundAboveThePlaneLeavesTheSlopesRiseOut) {
  TerrainOptions to = smallField();
  to.slope = 0.12;
  const Terrain terrain(to);
  const TerrainCollision ground(terrain, TerrainCollisionOptions{});
  const double x = terrain.x0_m() + 8.0, y = terrain.y0_m() + 6.0;
  const double above = ground.maxHeightAbovePlaneOver(x, y, x + 3.0, y + 2.0);
  // The rise of the plane across the rectangle is 0.36 m; the bumps' RMS is a few centimetres.
  EXPECT_LT(above - (terrain.height(x, y) - ground.planeHeight(x, y)), 0.2);
  EXPECT_GT(ground.planeHeight(x + 3.0, y) - ground.planeHeight(x, y), 0.35);
}

}  // namespace
}  // namespace ft
