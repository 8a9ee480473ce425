#include "vehicle/actuation.h"

#include <algorithm>
#include <cmath>

namespace ft {

Actuation::Actuation(const DrivelineOptions& driveline, const SteeringOptions& steering,
                     double period_s, double delta0_rad)
    : speed_(driveline, period_s), steering_(steering, delta0_rad), period_s_(period_s) {}

void Actuation::command(const Command& cmd) {
  speed_.command(cmd.u1_mps, cmd.brake);
  steering_.command(cmd.brake ? 0.0 : cmd.u2_radps);
}

double Actuation::advance(double dt_s, double wheel_speed_mps) {
  const long ticks_per_actuation = std::max(1L, std::lround(period_s_ / dt_s));
  if (tick_ % ticks_per_actuation == 0) speed_.update(wheel_speed_mps);
  ++tick_;
  const double axle_torque_nm = speed_.advance(dt_s);
  steering_.advance(dt_s);
  return axle_torque_nm;
}

}  // namespace ft
