#pragma once
// The tractor's actuation (docs/design.md, section 8): the wheel-speed PID on the simulator's
// actuation ticks (Plant::actuate), the pedal lag and the steering servo on every physics tick
// (actuators.h). The schedule is the simulator's alone. SI units.

#include "engine/types.h"
#include "vehicle/actuators.h"
#include "vehicle/tractor_params.h"

namespace ft {

class Actuation {
 public:
  /// @param period_s  actuation period [s], > 0 (the paper's 5 ms)
  /// @param delta0_rad initial steering angle [rad]
  Actuation(const DrivelineOptions& driveline, const SteeringOptions& steering, double period_s,
            double delta0_rad);

  /// An actuation tick: the command in force reaches the actuators (braking also zeroes the
  /// steering rate), and the PID updates on the measured rear wheel speed [m/s].
  void tick(const Command& cmd, double wheel_speed_mps);
  /// One physics tick of dt_s: the pedal lag and the steering servo. Returns the axle torque
  /// [N m].
  double advance(double dt_s);

  /// Drive in neutral (no torque; the brake still works) or engaged again.
  void setDriveEngaged(bool engaged) { speed_.setEngaged(engaged); }
  bool brake() const { return speed_.brake(); }
  bool driveEngaged() const { return speed_.engaged(); }
  /// The wheel-speed command in force [m/s].
  double speedCommand_mps() const { return speed_.command_mps(); }
  double steeringAngle_rad() const { return steering_.angle_rad(); }

 private:
  WheelSpeedActuator speed_;
  SteeringServo steering_;
};

}  // namespace ft
