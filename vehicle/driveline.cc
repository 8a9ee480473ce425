#include "vehicle/driveline.h"

namespace ft {

Driveline::Driveline(const DrivelineOptions& options, double front_radius_m, double rear_radius_m)
    : four_wheel_drive_(options.four_wheel_drive),
      front_lead_(options.front_lead),
      front_radius_m_(front_radius_m),
      rear_radius_m_(rear_radius_m) {}

std::array<double, 4> Driveline::spins_radps(const std::array<WheelStep, 4>& wheels,
                                             double axle_torque_nm, bool brake) const {
  std::array<double, 4> omega_plus;
  if (four_wheel_drive_) {
    if (brake) {
      omega_plus = {0.0, 0.0, 0.0, 0.0};
    } else {
      omega_plus = fourWheelDrive(wheels, axle_torque_nm);
    }
    return omega_plus;
  }
  for (int i = 0; i < 4; ++i) {
    const bool driven = i >= kRL;
    if (driven && brake) {
      omega_plus[i] = 0.0;
    } else {
      omega_plus[i] =
          wheels[i].freeOmega() + (driven ? wheels[i].torqueGain() * 0.5 * axle_torque_nm : 0.0);
    }
  }
  return omega_plus;
}

std::array<double, 4> Driveline::spinsAtCarrierSpeed_radps(const std::array<WheelStep, 4>& wheels,
                                                           double rear_carrier_radps) const {
  // Carrier omega_c = a + b T_axle (see the header): T_axle = (omega_c - a) / b, both wheels of
  // the axle then at A_i + B_i T_axle / 2.
  const auto axle = [&](int left, int right, double target_radps, std::array<double, 4>& out) {
    const double a = 0.5 * (wheels[left].freeOmega() + wheels[right].freeOmega());
    const double b = 0.25 * (wheels[left].torqueGain() + wheels[right].torqueGain());
    const double torque_nm = (target_radps - a) / b;
    for (int i : {left, right})
      out[i] = wheels[i].freeOmega() + wheels[i].torqueGain() * 0.5 * torque_nm;
  };
  std::array<double, 4> omega_plus = {wheels[kFL].freeOmega(), wheels[kFR].freeOmega(), 0.0, 0.0};
  axle(kRL, kRR, rear_carrier_radps, omega_plus);
  if (four_wheel_drive_) {
    const double n = (1.0 + front_lead_) * rear_radius_m_ / front_radius_m_;
    axle(kFL, kFR, n * rear_carrier_radps, omega_plus);
  }
  return omega_plus;
}

std::array<double, 4> Driveline::fourWheelDrive(const std::array<WheelStep, 4>& wheels,
                                                double axle_torque_nm) const {
  const double n = (1.0 + front_lead_) * rear_radius_m_ / front_radius_m_;
  const double a_r = 0.5 * (wheels[kRL].freeOmega() + wheels[kRR].freeOmega());
  const double b_r = 0.25 * (wheels[kRL].torqueGain() + wheels[kRR].torqueGain());
  const double a_f = 0.5 * (wheels[kFL].freeOmega() + wheels[kFR].freeOmega());
  const double b_f = 0.25 * (wheels[kFL].torqueGain() + wheels[kFR].torqueGain());
  const double t_f = (n * a_r + n * b_r * axle_torque_nm - a_f) / (b_f + n * n * b_r);
  const double t_r = axle_torque_nm - n * t_f;
  std::array<double, 4> omega_plus;
  for (int i = 0; i < 4; ++i) {
    const double t = 0.5 * (i < kRL ? t_f : t_r);
    omega_plus[i] = wheels[i].freeOmega() + wheels[i].torqueGain() * t;
  }
  return omega_plus;
}

}  // namespace ft
