#pragma once
// The tractor's actuation on its schedule (docs/design.md, section 8): the wheel-speed PID on
// actuation ticks, the pedal lag and the steering servo on every physics tick (actuators.h). The
// plant interface hands the plant only its physics tick dt, so the actuation tick is every
// n = max(1, round(period / dt)) physics ticks, counted from the first — the simulator's own
// actuation ticks, where commands arrive, whenever its period is the scenario's actuation period.
// SI units.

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

  /// The latest command reaches the actuators; braking also zeroes the steering rate.
  void command(const Command& cmd);
  /// One physics tick of dt_s: the PID on an actuation tick, on the measured rear wheel speed
  /// [m/s]; then the lags. Returns the axle torque [N m].
  double advance(double dt_s, double wheel_speed_mps);

  /// Drive in neutral (no torque; the brake still works) or engaged again.
  void setDriveEngaged(bool engaged) { speed_.setEngaged(engaged); }
  bool brake() const { return speed_.brake(); }
  double steeringAngle_rad() const { return steering_.angle_rad(); }

 private:
  WheelSpeedActuator speed_;
  SteeringServo steering_;
  double period_s_;
  long tick_ = 0;
};

}  // namespace ft
