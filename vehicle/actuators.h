#pragma once
// Actuators of the physical tractor (docs/design.md, section 8): the wheel-speed command through a
// PID on a pedal (swash-plate) actuator with lag and a torque limit, a brake that locks the wheels,
// the steering-rate command through a servo with lag, gain error, rate limit and a mechanical stop,
// and the Ackermann linkage. The PID runs on actuation ticks (5 ms); the lags and the servo are
// integrated exactly over every physics tick. SI units.

#include "vehicle/tractor_params.h"

namespace ft {

/// Wheel-speed loop: PID on the rear wheel speed (r_e mean(omega_RL, omega_RR)), pedal with
/// first-order lag, axle torque = pedal * torque_max.
class WheelSpeedActuator {
 public:
  WheelSpeedActuator(const DrivelineOptions& options, double period_s);

  /// Latest command (held until the next).
  void command(double u1_mps, bool brake) {
    u1_mps_ = u1_mps;
    brake_ = brake;
  }
  /// The PID, once per actuation period, on the measured wheel speed [m/s].
  void update(double wheel_speed_mps);
  /// Pedal lag over dt_s; returns the axle torque [N m].
  double advance(double dt_s);
  double axleTorque() const { return pedal_ * options_.torque_max_nm; }
  bool brake() const { return brake_; }
  /// The wheel-speed command in force [m/s].
  double command_mps() const { return u1_mps_; }
  bool engaged() const { return engaged_; }
  /// Drive disengaged (neutral): no torque, the integrator cleared.
  void setEngaged(bool engaged);

 private:
  DrivelineOptions options_;
  double period_s_;
  double u1_mps_ = 0.0;
  bool brake_ = false;
  bool engaged_ = true;
  double integral_m_ = 0.0;
  double last_speed_mps_ = 0.0;
  bool have_last_ = false;
  double demand_ = 0.0;  // PID output in [-1, 1]
  double pedal_ = 0.0;   // lagged pedal in [-1, 1]
};

/// Steering-rate servo: realized rate r' = (gain u2 - r) / lag, |r| <= rate_max, the angle stops
/// at +-stop_rad. The angle is the bicycle-equivalent one the potentiometer reads.
class SteeringServo {
 public:
  SteeringServo(const SteeringOptions& options, double delta0_rad);

  void command(double u2_radps) { u2_radps_ = u2_radps; }
  void advance(double dt_s);
  double angle_rad() const { return delta_rad_; }
  double rate_radps() const { return rate_radps_; }

 private:
  SteeringOptions options_;
  double u2_radps_ = 0.0;
  double delta_rad_ = 0.0;
  double rate_radps_ = 0.0;
};

/// Road-wheel angles of an Ackermann linkage for the bicycle-equivalent angle delta:
/// cot(delta_L) = cot(delta) - t / (2 l), cot(delta_R) = cot(delta) + t / (2 l).
struct AckermannAngles {
  double left_rad = 0.0;
  double right_rad = 0.0;
};
AckermannAngles ackermann(double delta_rad, double wheelbase_m, double track_m);
/// The same as unit headings (cos, sin) of the left and right wheels, without trigonometry
/// beyond tan(delta): the physics tick's form.
void ackermannHeadings(double delta_rad, double wheelbase_m, double track_m, double& cl, double& sl,
                       double& cr, double& sr);

}  // namespace ft
