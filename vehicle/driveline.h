#pragma once
// The tractor's drive line (docs/design.md, section 8): the hydrostatic drive's axle torque T to an
// open rear differential, and in four-wheel drive on through a rigid transfer case with lead to an
// open front differential; a brake that locks the driven wheels. SI units; wheels FL, FR, RL, RR.
//
// Each wheel's implicit step is linear in its drive torque: omega+_i = A_i + B_i T_i
// (wheel.h). An open differential gives both wheels of an axle the same torque, T_axle / 2, so the
// axle's carrier turns at omega_c = a + b T_axle with a = mean(A), b = mean(B) / 2. In 4WD the
// transfer case ties the carriers, omega_c,front = n omega_c,rear with
//   n = (1 + lead) r_rear / r_front,
// and passes the power: T = T_rear + n T_front. Both together give
//   T_front = (n a_r + n b_r T - a_f) / (b_f + n^2 b_r),   T_rear = T - n T_front.

#include <array>

#include "vehicle/tractor_params.h"
#include "vehicle/wheel.h"

namespace ft {

class Driveline {
 public:
  /// @param front_radius_m, rear_radius_m unloaded tire radii [m], > 0 (the lead's ratio)
  Driveline(const DrivelineOptions& options, double front_radius_m, double rear_radius_m);

  /// The wheels' spins after the tick [rad/s] for the axle torque [N m] of the hydrostatic drive,
  /// given each wheel's linear spin response; braked, the driven wheels stop.
  std::array<double, 4> spins_radps(const std::array<WheelStep, 4>& wheels, double axle_torque_nm,
                                    bool brake) const;
  /// The ideal wheel-speed loop's spins [rad/s]: each driven axle's open differential gets the
  /// torque that turns its carrier at exactly the target, the rear's `rear_carrier_radps` and in
  /// 4WD the front's n times that; undriven wheels roll free.
  std::array<double, 4> spinsAtCarrierSpeed_radps(const std::array<WheelStep, 4>& wheels,
                                                  double rear_carrier_radps) const;

 private:
  std::array<double, 4> fourWheelDrive(const std::array<WheelStep, 4>& wheels,
                                       double axle_torque_nm) const;

  bool four_wheel_drive_;
  double front_lead_;
  double front_radius_m_, rear_radius_m_;
};

}  // namespace ft
