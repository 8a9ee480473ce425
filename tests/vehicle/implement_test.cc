#include "vehicle/implement.h"

#include <gtest/gtest.h>

#include "tests/vehicle/flat_field.h"

namespace ft {
namespace {

constexpr double kTol = 1e-9;

// The draft on the chassis driving east at v, its hitch 1 m behind the centre of mass.
void draftAt(double v_mps, const ImplementOptions& o, Eigen::Vector3d& force,
             Eigen::Vector3d& torque) {
  const Terrain t(flatField());
  const Implement implement(o, Eigen::Vector3d(-1.0, 0.0, -0.2));
  force.setZero();
  torque.setZero();
  implement.addDraft(t, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                     Eigen::Vector3d(v_mps, 0.0, 0.0), Eigen::Vector3d::Zero(), force, torque);
}

TEST(ImplementTest, AtTheReferenceSpeedTheDraftIsTheSoilsShare) {
  const ImplementOptions o;
  Eigen::Vector3d f, m;
  draftAt(o.reference_speed_mps, o, f, m);
  const double factor = Terrain(flatField()).soilParams(SoilType::kWetGrass).draft_factor;
  EXPECT_NEAR(f.x(), -o.draft_n * factor, kTol);
  EXPECT_NEAR(f.y(), 0.0, kTol);
  EXPECT_NEAR(f.z(), 0.0, kTol);
  // Applied behind and below the centre of mass, the pull pitches the nose down (+y moment).
  EXPECT_NEAR(m.y(), 0.2 * o.draft_n * factor, kTol);
}

TEST(ImplementTest, TheDraftFadesInFromRest) {
  const ImplementOptions o;
  Eigen::Vector3d f_rest, f_slow, f_full, m;
  draftAt(0.0, o, f_rest, m);
  draftAt(0.5 * o.fade_speed_mps, o, f_slow, m);
  draftAt(o.fade_speed_mps, o, f_full, m);
  EXPECT_EQ(f_rest.norm(), 0.0);
  EXPECT_LT(f_slow.x(), 0.0);
  EXPECT_GT(f_slow.x(), f_full.x());
  Eigen::Vector3d f_back;
  draftAt(-o.fade_speed_mps, o, f_back, m);
  EXPECT_NEAR(f_back.x(), -f_full.x(), kTol);
}

TEST(ImplementTest, ADisabledImplementPullsNothing) {
  ImplementOptions o;
  o.enabled = false;
  Eigen::Vector3d f, m;
  draftAt(1.5, o, f, m);
  EXPECT_EQ(f, Eigen::Vector3d::Zero());
  EXPECT_EQ(m, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace ft
