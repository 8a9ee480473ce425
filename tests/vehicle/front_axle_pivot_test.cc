#include "vehicle/front_axle_pivot.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

constexpr double kTol = 1e-12;
constexpr double kTrack_m = 0.95;
constexpr double kStop_rad = 10.0 * M_PI / 180.0;

FrontAxlePivot pivot() {
  return FrontAxlePivot(Eigen::Vector3d(0.84, 0.0, -0.2), kTrack_m, 0.1, kStop_rad);
}

TEST(FrontAxlePivotTest, LevelGroundUnderALevelChassisKeepsTheAxleLevel) {
  FrontAxlePivot p = pivot();
  p.settle(0.0, 0.0, Eigen::Matrix3d::Identity(), 0.001);
  EXPECT_NEAR(p.angle_rad(), 0.0, kTol);
  Eigen::Vector3d left, right;
  p.hubs_W(Eigen::Vector3d(1.0, 2.0, 0.5), Eigen::Matrix3d::Identity(), left, right);
  EXPECT_NEAR(left.z(), 0.4, kTol);
  EXPECT_NEAR(right.z(), 0.4, kTol);
  EXPECT_NEAR(left.y() - right.y(), kTrack_m, kTol);
}

// A step under the left wheel rolls the axle so that both hubs rise by the ground's difference:
// equal deflections.
TEST(FrontAxlePivotTest, AStepUnderOneWheelKeepsTheDeflectionsEqual) {
  FrontAxlePivot p = pivot();
  const double step_m = 0.05;
  p.settle(step_m, 0.0, Eigen::Matrix3d::Identity(), 0.001);
  EXPECT_NEAR(p.angle_rad(), std::asin(step_m / kTrack_m), kTol);
  EXPECT_NEAR(p.rate_radps(), p.angle_rad() / 0.001, 1e-9);
  Eigen::Vector3d left, right;
  p.hubs_W(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), left, right);
  EXPECT_NEAR(left.z() - right.z(), step_m, kTol);
}

TEST(FrontAxlePivotTest, TheStopLimitsTheAngleAndThenPassesTheMoment) {
  FrontAxlePivot p = pivot();
  p.settle(0.5, 0.0, Eigen::Matrix3d::Identity(), 0.001);
  EXPECT_DOUBLE_EQ(p.angle_rad(), kStop_rad);
  Eigen::Vector3d moment(3.0, 2.0, 1.0);
  p.passMoment(Eigen::Vector3d::UnitX(), moment);
  EXPECT_EQ(moment, Eigen::Vector3d(3.0, 2.0, 1.0));
}

TEST(FrontAxlePivotTest, OffTheStopThePivotPassesNoMomentAboutItsAxis) {
  FrontAxlePivot p = pivot();
  p.settle(0.02, 0.0, Eigen::Matrix3d::Identity(), 0.001);
  Eigen::Vector3d moment(3.0, 2.0, 1.0);
  p.passMoment(Eigen::Vector3d::UnitX(), moment);
  EXPECT_EQ(moment, Eigen::Vector3d(0.0, 2.0, 1.0));
}

}  // namespace
}  // namespace ft
