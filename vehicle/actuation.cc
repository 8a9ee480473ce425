#include "vehicle/actuation.h"

#include <algorithm>
#include <cmath>

namespace ft {

Actuation::Actuation(const DrivelineOptions& driveline, const SteeringOptions& steering,
                     double period_s, double delta0_rad)
    : period_s_(period_s),
      pid_period_s_(std::min(period_s, kWheelSpeedPidMaxPeriod_s)),
      speed_(driveline, pid_period_s_),
      steering_(steering, delta0_rad) {}

void Actuation::tick(const Command& cmd, double wheel_speed_mps) {
  speed_.command(cmd.u1_mps, cmd.brake);
  steering_.command(cmd.brake ? 0.0 : cmd.u2_radps);
  speed_.update(wheel_speed_mps);
  since_pid_s_ = 0.0;
}

double Actuation::advance(double dt_s, double wheel_speed_mps) {
  if (period_s_ > pid_period_s_) {
    // Between actuation ticks the PID keeps its own period (the tick itself updates it too).
    if (since_pid_s_ >= pid_period_s_ * (1.0 - 1e-9)) {
      speed_.update(wheel_speed_mps);
      since_pid_s_ -= pid_period_s_;
    }
    since_pid_s_ += dt_s;
  }
  const double axle_torque_nm = speed_.advance(dt_s);
  steering_.advance(dt_s);
  return axle_torque_nm;
}

}  // namespace ft
