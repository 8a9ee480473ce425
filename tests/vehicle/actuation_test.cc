#include "vehicle/actuation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kPeriod_s = 0.005;

// At the paper's period the PID sees the wheel speed only on actuation ticks (Plant::actuate):
// between them the torque follows the last update, whatever the wheels do.
TEST(ActuationTest, ThePidUpdatesOnlyOnActuationTicks) {
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.0),
      b(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.0);
  a.tick(Command{1.0, 0.0}, 0.0);
  b.tick(Command{1.0, 0.0}, 0.0);
  for (int tick = 0; tick < 5; ++tick) {
    EXPECT_EQ(a.advance(kDt_s, 0.0), b.advance(kDt_s, 0.1 * tick)) << tick;
  }
  // The next actuation tick reads different wheel speeds: the torques part.
  a.tick(Command{1.0, 0.0}, 0.0);
  b.tick(Command{1.0, 0.0}, 0.8);
  EXPECT_NE(a.advance(kDt_s, 0.0), b.advance(kDt_s, 0.8));
}

// A longer actuation period holds the command, not the PID: the PID still updates every
// kWheelSpeedPidMaxPeriod_s on the wheel speed between actuation ticks.
TEST(ActuationTest, ThePidKeepsItsOwnPeriodUnderALongActuationPeriod) {
  constexpr double kLong_s = 0.1;
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kLong_s, 0.0),
      b(DrivelineOptions{}, SteeringOptions{}, kLong_s, 0.0);
  a.tick(Command{1.0, 0.0}, 0.0);
  b.tick(Command{1.0, 0.0}, 0.0);
  const int pid_ticks = static_cast<int>(std::lround(kWheelSpeedPidMaxPeriod_s / kDt_s));
  for (int tick = 0; tick < pid_ticks; ++tick) {
    EXPECT_EQ(a.advance(kDt_s, 0.0), b.advance(kDt_s, 0.0)) << tick;
  }
  // The first PID update between actuation ticks reads different wheel speeds.
  EXPECT_NE(a.advance(kDt_s, 0.0), b.advance(kDt_s, 0.8));
}

TEST(ActuationTest, BrakingStopsTheTorqueAndTheSteering) {
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.1);
  Command c{1.0, 0.5};
  c.brake = true;
  for (int tick = 0; tick < 50; ++tick) {
    if (tick % 5 == 0) a.tick(c, 0.0);
    EXPECT_EQ(a.advance(kDt_s, 0.0), 0.0);
  }
  EXPECT_TRUE(a.brake());
  EXPECT_DOUBLE_EQ(a.steeringAngle_rad(), 0.1);
}

TEST(ActuationTest, ANeutralDriveGivesNoTorque) {
  Actuation a(DrivelineOptions{}, SteeringOptions{}, kPeriod_s, 0.0);
  a.setDriveEngaged(false);
  for (int tick = 0; tick < 20; ++tick) {
    if (tick % 5 == 0) a.tick(Command{1.0, 0.0}, 0.0);
    EXPECT_EQ(a.advance(kDt_s, 0.0), 0.0);
  }
}

}  // namespace
}  // namespace ft
