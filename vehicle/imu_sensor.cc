#include "vehicle/imu_sensor.h"

#include <cmath>

namespace ft {

ImuSensor::Instrument::Instrument(const ImuInstrumentOptions& o, std::uint64_t seed,
                                  const char* noise_stream, const char* walk_stream)
    : o_(o),
      noise_rng_(seed, noise_stream),
      walk_rng_(seed, walk_stream),
      fault_{ScalarSensorFault(o.fault), ScalarSensorFault(o.fault), ScalarSensorFault(o.fault)} {}

Eigen::Vector3d ImuSensor::Instrument::read(const Eigen::Vector3d& truth, double t_s, double dt_s,
                                            double gain) {
  // A first sample with no interval behind it has no mean to be noisy about.
  const double T = dt_s > 0.0 ? dt_s : 0.0;
  const double white_sigma = T > 0.0 ? o_.noise_density / std::sqrt(T) : 0.0;
  const double walk_sigma = o_.bias_walk * std::sqrt(T);
  Eigen::Vector3d y;
  for (int a = 0; a < 3; ++a) {
    const double n = noise_rng_.normal();
    const double n_walk = walk_rng_.normal();
    walk_(a) += gain * walk_sigma * n_walk;
    y(a) = fault_[a].read(t_s, truth(a), walk_(a) + gain * white_sigma * n);
  }
  return y;
}

ImuSensor::ImuSensor(const ImuOptions& options, bool noise, std::uint64_t seed)
    : options_(options),
      noise_(noise),
      gyro_(options.gyro, seed, "sensors.gyro.noise", "sensors.gyro.bias_walk"),
      accel_(options.accel, seed, "sensors.accel.noise", "sensors.accel.bias_walk") {}

void ImuSensor::measure(const ImuTruth& truth, double t_s, double dt_s, Measurement& y) {
  const double gain = noise_ ? 1.0 : 0.0;
  y.imu_valid = true;
  y.gyro_B_radps = gyro_.read(truth.rate_B_radps, t_s, dt_s, gain);
  y.accel_B_mps2 = accel_.read(truth.force_B_mps2, t_s, dt_s, gain);
}

}  // namespace ft
