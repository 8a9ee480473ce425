#pragma once
// The inertial measurement unit of the Bullet tractor: a 3-axis gyro and a 3-axis accelerometer
// on the chassis, their axes those of the vehicle frame B (x forward, y left, z up). Like a
// strapdown IMU that reports integrated increments (delta-angle, delta-velocity), it hands the
// sample the means over the last interval T of
//   gyro:   omega_B = R_WB' omega_W                                     [rad/s]
//   accel:  f_B = R_WB' (a_W - g_W),  g_W = (0, 0, -g)                 [m/s^2]
// at its mounting point, so that at rest it reads R_WB' (0, 0, g): gravity, tilted with the
// chassis. Each axis reads
//   y = scale (truth) + bias + b_k + (N / sqrt(T)) n,   b_k = b_{k-1} + B sqrt(T) n',
// with n, n' ~ N(0, 1): white noise of density N (the mean of white noise over T has the standard
// deviation N / sqrt(T)), bias instability as a random walk of density B, and the fault of
// sensor_fault.h (offset, scale error, stuck window), the same on every axis of one instrument.
// Each instrument draws its noise and its walk from streams of its own, three numbers per sample
// each, noisy or not, so that no option shifts another sensor's numbers. SI units.

#include <Eigen/Core>

#include <cstdint>

#include "engine/random.h"
#include "engine/types.h"
#include "vehicle/sensor_fault.h"

namespace ft {

/// One instrument (gyro or accelerometer) of the IMU.
struct ImuInstrumentOptions {
  /// White-noise density N [unit * s^0.5: rad/s/sqrt(Hz) or m/s^2/sqrt(Hz)], >= 0.
  double noise_density = 0.0;
  /// Density B of the bias random walk [unit / s^0.5: rad/s/sqrt(s) or m/s^2/sqrt(s)], >= 0.
  double bias_walk = 0.0;
  ScalarSensorFaultOptions fault;  ///< offset [unit], scale error [-], stuck window [s]
};

/// The IMU's options. Defaults: a MEMS unit of the class agricultural terrain compensators carry.
struct ImuOptions {
  /// Mounting point, from the rear-axle centre in B [m]: on the chassis above the rear axle,
  /// under the seat.
  Eigen::Vector3d p_RA_mount_B_m = Eigen::Vector3d(0.0, 0.0, 0.5);
  ImuInstrumentOptions gyro{3e-4, 2e-5, {}};   ///< [rad/s/sqrt(Hz)], [rad/s/sqrt(s)]
  ImuInstrumentOptions accel{2e-3, 2e-4, {}};  ///< [m/s^2/sqrt(Hz)], [m/s^2/sqrt(s)]
};

/// The true means over an interval that the IMU sees.
struct ImuTruth {
  Eigen::Vector3d rate_B_radps = Eigen::Vector3d::Zero();  ///< mean angular rate in B [rad/s]
  Eigen::Vector3d force_B_mps2 = Eigen::Vector3d::Zero();  ///< mean specific force in B [m/s^2]
};

/// The IMU's noise, bias walks and faults. No allocation; deterministic in the seed.
class ImuSensor {
 public:
  /// @param noise false: no white noise and no bias walk (the faults still apply)
  ImuSensor(const ImuOptions& options, bool noise, std::uint64_t seed);

  /// Fills y's IMU fields with the readings at t_s of the means over the dt_s before it.
  void measure(const ImuTruth& truth, double t_s, double dt_s, Measurement& y);

  const ImuOptions& options() const { return options_; }

 private:
  /// One instrument's three axes.
  class Instrument {
   public:
    Instrument(const ImuInstrumentOptions& o, std::uint64_t seed, const char* noise_stream,
               const char* walk_stream);
    Eigen::Vector3d read(const Eigen::Vector3d& truth, double t_s, double dt_s, double gain);

   private:
    ImuInstrumentOptions o_;
    RandomStream noise_rng_, walk_rng_;
    Eigen::Vector3d walk_ = Eigen::Vector3d::Zero();
    ScalarSensorFault fault_[3];
  };

  ImuOptions options_;
  bool noise_;
  Instrument gyro_, accel_;
};

}  // namespace ft
