#include "vehicle/actuation.h"

#include <gtest/gtest.h>

namespace ft {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kPeriod_s = 0.005;

// The PID sees the wheel speed only on actuation ticks: a reading between them changes nothing
// until the next one.
TEST(ActuationTest, ThePidRunsOnlyOnActuationTicks) {
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.0),
      b(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.0);
  a.command(Command{1.0, 0.0});
  b.command(Command{1.0, 0.0});
  for (int tick = 0; tick < 5; ++tick) {
    const double speed_b = tick == 0 ? 0.0 : 0.8;
    EXPECT_EQ(a.advance(kDt_s, 0.0), b.advance(kDt_s, speed_b)) << tick;
  }
  EXPECT_NE(a.advance(kDt_s, 0.0), b.advance(kDt_s, 0.8));
}

TEST(ActuationTest, BrakingStopsTheTorqueAndTheSteering) {
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.1);
  Command c{1.0, 0.5};
  c.brake = true;
  a.command(c);
  for (int tick = 0; tick < 50; ++tick) EXPECT_EQ(a.advance(kDt_s, 0.0), 0.0);
  EXPECT_TRUE(a.brake());
  EXPECT_DOUBLE_EQ(a.steeringAngle_rad(), 0.1);
}

TEST(ActuationTest, ANeutralDriveGivesNoTorque) {
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.0);
  a.setDriveEngaged(false);
  a.command(Command{1.0, 0.0});
  for (int tick = 0; tick < 20; ++tick) EXPECT_EQ(a.advance(kDt_s, 0.0), 0.0);
}

}  // namespace
}  // namespace ft
