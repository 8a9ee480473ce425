#include "vehicle/sensor_suite.h"

namespace ft {

SensorSuite::Channel::Channel(std::uint64_t seed, std::string_view stream, double sigma,
                              const ScalarSensorFaultOptions& fault)
    : rng_(seed, stream), sigma_(sigma), fault_(fault) {}

double SensorSuite::Channel::read(double t_s, double truth, double noise_gain) {
  const double n = rng_.normal();
  return fault_.read(t_s, truth, noise_gain * sigma_ * n);
}

SensorSuite::SensorSuite(const SensorSuiteOptions& options, std::uint64_t seed,
                         std::string_view gps_core_stream)
    : noise_(options.noise),
      steer_angle_noise_(options.steer_angle_noise),
      wheel_speed_noise_(options.wheel_speed_noise),
      steer_rate_noise_(options.steer_rate_noise),
      gps_(options.gps, options.noise, seed, gps_core_stream),
      steer_angle_(seed, "sensors.steer_angle", options.steer_angle_sigma_rad,
                   options.steer_angle_fault),
      wheel_speed_(seed, "sensors.wheel_speed", options.wheel_speed_sigma_mps,
                   options.wheel_speed_fault),
      steer_rate_(seed, "sensors.steer_rate", options.steer_rate_sigma_radps,
                  options.steer_rate_fault) {}

Measurement SensorSuite::measure(const SensedTruth& truth, double t_s, double dt_s) {
  Measurement y;
  y.t_s = t_s;
  const GpsFix fix = gps_.measure(truth.antenna_W_m, t_s, dt_s);
  y.gps_W_m = fix.position_m;
  y.gps_valid = fix.valid;
  y.gps_stamp_s = fix.stamp_s;
  const auto gain = [this](bool channel_noise) { return noise_ && channel_noise ? 1.0 : 0.0; };
  y.delta_rad = steer_angle_.read(t_s, truth.steer_angle_rad, gain(steer_angle_noise_));
  y.u1_mps = wheel_speed_.read(t_s, truth.wheel_speed_mps, gain(wheel_speed_noise_));
  y.u2_radps = steer_rate_.read(t_s, truth.steer_rate_radps, gain(steer_rate_noise_));
  y.delta_stamp_s = steer_angle_.stamp_s();
  y.u1_stamp_s = wheel_speed_.stamp_s();
  y.u2_stamp_s = steer_rate_.stamp_s();
  return y;
}

}  // namespace ft
