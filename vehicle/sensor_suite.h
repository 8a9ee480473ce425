#pragma once
// The sensors of the paper (Sec. 5) that both plants carry: the RTK-GPS at the antenna (its error
// model in gps_sensor.h), the steering potentiometer, the wheel-speed sensor and the
// steering-rate sensor. Each of the three actuation sensors reads
//   y = scale truth + bias + sigma n,   n ~ N(0, 1) from its own stream,
// with the fault of sensor_fault.h (calibration error, stuck window). Every stream draws every
// sample, noisy or not, valid or not, so that one option never shifts another's random numbers.
// A plant supplies the true values; the suite turns them into a Measurement. Frame W (x east,
// y north, z up); SI units.

#include <Eigen/Core>

#include <cstdint>
#include <string_view>

#include "engine/random.h"
#include "engine/types.h"
#include "vehicle/gps_sensor.h"
#include "vehicle/sensor_fault.h"

namespace ft {

/// Noise and faults of the four sensors.
struct SensorSuiteOptions {
  bool noise = true;                           ///< false: noise-free measurements
  /// Per actuation sensor, with `noise` on: false reads that sensor without noise (its sigma
  /// stays what the estimators weigh it by). The GPS's is GpsErrorOptions::position_error.
  bool steer_angle_noise = true, wheel_speed_noise = true, steer_rate_noise = true;
  GpsErrorOptions gps;                         ///< the GPS error model [m, s]
  double steer_angle_sigma_rad = 0.01745;      ///< potentiometer [rad], >= 0
  double wheel_speed_sigma_mps = 0.1;          ///< [m/s], >= 0
  double steer_rate_sigma_radps = 0.1;         ///< [rad/s], >= 0
  ScalarSensorFaultOptions steer_angle_fault;  ///< potentiometer [rad]
  ScalarSensorFaultOptions wheel_speed_fault;  ///< [m/s]
  ScalarSensorFaultOptions steer_rate_fault;   ///< [rad/s]
};

/// What the sensors see at a sample.
struct SensedTruth {
  Eigen::Vector2d antenna_W_m = Eigen::Vector2d::Zero();  ///< true antenna position [m]
  double steer_angle_rad = 0.0;   ///< bicycle-equivalent steering angle [rad]
  double wheel_speed_mps = 0.0;   ///< realized wheel speed over the last interval [m/s]
  double steer_rate_radps = 0.0;  ///< realized steering rate over the last interval [rad/s]
};

/// The four sensors of one plant. No allocation after construction; deterministic in the seed.
class SensorSuite {
 public:
  /// @param gps_core_stream name of the GPS core's random stream: each plant keeps its own, so
  ///        that runs recorded before the plants shared this suite replay bit for bit.
  SensorSuite(const SensorSuiteOptions& options, std::uint64_t seed,
              std::string_view gps_core_stream);

  /// The measurement at t_s, dt_s after the previous one.
  Measurement measure(const SensedTruth& truth, double t_s, double dt_s);

 private:
  /// One actuation sensor: Gaussian noise of sigma (in the sensor's unit) and a fault.
  class Channel {
   public:
    Channel(std::uint64_t seed, std::string_view stream, double sigma,
            const ScalarSensorFaultOptions& fault);
    /// The reading at t_s of the true value; noise_gain 0 switches the noise off.
    double read(double t_s, double truth, double noise_gain);
    double stamp_s() const { return fault_.stamp_s(); }

   private:
    RandomStream rng_;
    double sigma_;
    ScalarSensorFault fault_;
  };

  bool noise_;
  bool steer_angle_noise_, wheel_speed_noise_, steer_rate_noise_;
  GpsSensor gps_;
  Channel steer_angle_, wheel_speed_, steer_rate_;
};

}  // namespace ft
