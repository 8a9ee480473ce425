#include "vehicle/kinematic_plant.h"

namespace ft {

SensorSuiteOptions paperSensors() {
  SensorSuiteOptions s;
  s.gps.tail_probability = 0.0;
  s.gps.multipath_sigma_m = 0.0;
  s.gps.float_rate_per_s = 0.0;
  s.gps.dropout_rate_per_s = 0.0;
  return s;
}

KinematicPlant::KinematicPlant(const KinematicPlantOptions& options, const StateVec& x0,
                               std::uint64_t seed)
    : options_(options),
      model_(options.wheelbase_m, options.antenna_offset_m),
      z_(augment(x0, ParamVec(options.kappa, options.mu))),
      sensors_(options.sensors, seed, "sensors.gps") {
  truth_.x = x0;
  truth_.kappa = options.kappa;
  truth_.mu = options.mu;
}

void KinematicPlant::actuate(const Command& cmd) {
  u_ = ControlVec(cmd.brake ? 0.0 : cmd.u1_mps, cmd.brake ? 0.0 : cmd.u2_radps);
}

void KinematicPlant::step(double dt_s) {
  const AugVec k1 = model_.f(z_, u_);
  const AugVec k2 = model_.f(z_ + 0.5 * dt_s * k1, u_);
  const AugVec k3 = model_.f(z_ + 0.5 * dt_s * k2, u_);
  const AugVec k4 = model_.f(z_ + dt_s * k3, u_);
  z_ += (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  int_u1_ += u_(Ix::u1) * dt_s;
  int_u2_ += u_(Ix::u2) * dt_s;
  int_t_ += dt_s;
  t_s_ += dt_s;
}

Measurement KinematicPlant::sample() {
  truth_.t_s = t_s_;
  truth_.x = z_.head<kNx>();
  truth_.u1_mps = int_t_ > 0.0 ? int_u1_ / int_t_ : u_(Ix::u1);
  truth_.u2_radps = int_t_ > 0.0 ? int_u2_ / int_t_ : u_(Ix::u2);
  int_u1_ = int_u2_ = int_t_ = 0.0;

  const Vec3 hs = model_.hState(z_);
  SensedTruth sensed;
  sensed.antenna_W_m = Eigen::Vector2d(hs(0), hs(1));
  sensed.steer_angle_rad = hs(2);
  sensed.wheel_speed_mps = truth_.u1_mps;
  sensed.steer_rate_radps = truth_.u2_radps;
  const Measurement y = sensors_.measure(sensed, t_s_, t_s_ - last_sample_t_s_);
  last_sample_t_s_ = t_s_;
  return y;
}

}  // namespace ft
