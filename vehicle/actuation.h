#pragma once
// The tractor's actuation (docs/design.md, section 8): the wheel-speed PID on the simulator's
// actuation ticks (Plant::actuate), the pedal lag and the steering servo on every physics tick
// (actuators.h). The schedule is the simulator's alone. SI units.

#include "engine/types.h"
#include "vehicle/actuators.h"
#include "vehicle/tractor_params.h"

namespace ft {

/// Longest period of the wheel-speed PID [s]: the drive's own controller runs at least this often,
/// whatever the actuation period. A wheel that slips couples the axle torque to its spin inertia
/// alone (about 1 s^-1 of speed loop time constant per 0.3 kg m^2 at full torque: milliseconds),
/// so a PID held for 0.1 s winds the wheel up to full torque and back and the tractor does not
/// drive; at 5 ms (the paper's actuation period) it does.
inline constexpr double kWheelSpeedPidMaxPeriod_s = 0.005;

class Actuation {
 public:
  /// @param period_s  actuation period [s], > 0 (the paper's 5 ms)
  /// @param delta0_rad initial steering angle [rad]
  Actuation(const DrivelineOptions& driveline, const SteeringOptions& steering, double period_s,
            double delta0_rad);

  /// An actuation tick: the command in force reaches the actuators (braking also zeroes the
  /// steering rate), and the PID updates on the measured rear wheel speed [m/s].
  void tick(const Command& cmd, double wheel_speed_mps);
  /// One physics tick of dt_s: the pedal lag and the steering servo; where the actuation period
  /// exceeds kWheelSpeedPidMaxPeriod_s, the PID also updates every kWheelSpeedPidMaxPeriod_s
  /// between actuation ticks, on `wheel_speed_mps` (the rear wheel speed at the tick's start).
  /// Returns the axle torque [N m].
  double advance(double dt_s, double wheel_speed_mps);

  /// Drive in neutral (no torque; the brake still works) or engaged again.
  void setDriveEngaged(bool engaged) { speed_.setEngaged(engaged); }
  bool brake() const { return speed_.brake(); }
  bool driveEngaged() const { return speed_.engaged(); }
  /// The wheel-speed command in force [m/s].
  double speedCommand_mps() const { return speed_.command_mps(); }
  double steeringAngle_rad() const { return steering_.angle_rad(); }

 private:
  double period_s_;           ///< actuation period [s]
  double pid_period_s_;       ///< min(period_s_, kWheelSpeedPidMaxPeriod_s) [s]
  double since_pid_s_ = 0.0;  ///< time since the PID's last update [s]
  WheelSpeedActuator speed_;
  SteeringServo steering_;
};

}  // namespace ft
