#include "vehicle/actuation.h"

#include <algorithm>
#include <cmath>

namespace ft {

Actuation::Actuation(const DrivelineOptions& driveline, const SteeringOptions& steering,
                     double period_s, double delta0_rad)
    : speed_(driveline, period_s), steering_(steering, delta0_rad) {}

void Actuation::tick(const Command& cmd, double wheel_speed_mps) {
  speed_.command(cmd.u1_mps, cmd.brake);
  steering_.command(cmd.brake ? 0.0 : cmd.u2_radps);
  speed_.update(wheel_speed_mps);
}

double Actuation::advance(double dt_s) {
  const double axle_torque_nm = speed_.advance(dt_s);
  steering_.advance(dt_s);
  return axle_torque_nm;
}

}  // namespace ft
