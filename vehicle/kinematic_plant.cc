#include "vehicle/kinematic_plant.h"

namespace ft {

KinematicPlant::KinematicPlant(const KinematicPlantOptions& options, const StateVec& x0,
                               std::uint64_t seed)
    : options_(options),
      model_(options.wheelbase_m, options.antenna_offset_m),
      z_(augment(x0, ParamVec(options.kappa, options.mu))),
      gps_rng_(seed, "sensors.gps"),
      steer_rng_(seed, "sensors.steer_angle"),
      wheel_rng_(seed, "sensors.wheel_speed"),
      rate_rng_(seed, "sensors.steer_rate"),
      steer_fault_(options.sensors.steer_angle_fault),
      wheel_fault_(options.sensors.wheel_speed_fault),
      rate_fault_(options.sensors.steer_rate_fault) {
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
  const SimpleSensorOptions& s = options_.sensors;
  truth_.t_s = t_s_;
  truth_.x = z_.head<kNx>();
  truth_.u1_mps = int_t_ > 0.0 ? int_u1_ / int_t_ : u_(Ix::u1);
  truth_.u2_radps = int_t_ > 0.0 ? int_u2_ / int_t_ : u_(Ix::u2);
  int_u1_ = int_u2_ = int_t_ = 0.0;

  const Vec3 hs = model_.hState(z_);
  Measurement y;
  y.t_s = t_s_;
  // Every stream draws every sample, noisy or not, valid or not, so one option never shifts
  // another's random numbers.
  const double nx = gps_rng_.normal(), ny = gps_rng_.normal();
  const double nd = steer_rng_.normal(), nu1 = wheel_rng_.normal(), nu2 = rate_rng_.normal();
  const double k = s.noise ? 1.0 : 0.0;
  y.gps_W_m = Eigen::Vector2d(hs(0) + k * s.gps_sigma_m * nx, hs(1) + k * s.gps_sigma_m * ny);
  y.gps_valid = !(s.dropout_start_s >= 0.0 && t_s_ >= s.dropout_start_s - 1e-9 &&
                  t_s_ < s.dropout_start_s + s.dropout_duration_s - 1e-9);
  y.delta_rad = steer_fault_.read(t_s_, hs(2), k * s.steer_angle_sigma_rad * nd);
  y.u1_mps = wheel_fault_.read(t_s_, truth_.u1_mps, k * s.wheel_speed_sigma_mps * nu1);
  y.u2_radps = rate_fault_.read(t_s_, truth_.u2_radps, k * s.steer_rate_sigma_radps * nu2);
  return y;
}

}  // namespace ft
