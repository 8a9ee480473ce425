#pragma once
// RTK-GPS error model (docs/design.md, section 8): a Gaussian core, heavy tails (a scale mixture),
// slow multipath drift (first-order Gauss–Markov), float-solution episodes (a bias drawn per
// episode) and dropouts flagged invalid, each configurable and each with its own random stream, so
// turning one off never shifts another's numbers. Frame W, metres.

#include <Eigen/Core>

#include <cstdint>
#include <string_view>

#include "engine/random.h"

namespace ft {

struct GpsErrorOptions {
  double sigma_m = 0.03;                    ///< Gaussian core, per axis [m] (the paper's RTK)
  double tail_probability = 0.02;           ///< share of fixes drawn from the wide component [-]
  double tail_scale = 4.0;                  ///< its sigma / sigma_m [-], >= 1
  double multipath_sigma_m = 0.01;          ///< stationary sigma of the drift, per axis [m]
  double multipath_tau_s = 20.0;            ///< its correlation time [s], > 0
  double float_rate_per_s = 1.0 / 600.0;    ///< episodes start at this rate [1/s]
  double float_duration_mean_s = 8.0;       ///< exponential durations [s]
  double float_sigma_m = 0.15;              ///< per-episode bias, per axis [m]
  double dropout_rate_per_s = 1.0 / 120.0;  ///< dropouts start at this rate [1/s]
  double dropout_duration_mean_s = 1.0;     ///< exponential durations [s]
  double dropout_start_s = -1.0;            ///< a scheduled dropout from here (negative: none) [s]
  double dropout_duration_s = 0.0;          ///< for this long [s]
  /// false: fixes without position error (core, tails, multipath, float bias), dropouts as
  /// configured; every stream still draws, so the other sensors' numbers stay the same [-]
  bool position_error = true;
  // Scheduled faults (negative start: none), for fault campaigns.
  double float_start_s = -1.0;        ///< a float-solution episode from here [s]
  double float_episode_s = 0.0;       ///< for this long [s]
  double float_bias_x_m = 0.0;        ///< its bias, east [m]
  double float_bias_y_m = 0.0;        ///< its bias, north [m]
  double jump_start_s = -1.0;         ///< a multipath jump from here [s]
  double jump_duration_s = 0.0;       ///< for this long [s]
  double jump_x_m = 0.0;              ///< its offset, east [m]
  double jump_y_m = 0.0;              ///< its offset, north [m]
  double stale_start_s = -1.0;        ///< the receiver repeats its last fix and stamp from here [s]
  double stale_duration_s = 0.0;      ///< for this long [s]
  double nonfinite_start_s = -1.0;    ///< valid fixes with a NaN position from here [s]
  double nonfinite_duration_s = 0.0;  ///< for this long [s]
};

/// One GPS fix.
struct GpsFix {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< reported antenna position [m]
  Eigen::Vector2d error_m = Eigen::Vector2d::Zero();     ///< reported - true (valid fixes) [m]
  /// false in a dropout (the position is then the last valid one); random dropouts only with
  /// noise on, the scheduled one always.
  bool valid = true;
  bool float_solution = false;  ///< inside a float episode
  double stamp_s = 0.0;         ///< when the receiver computed this fix [s]
};

class GpsSensor {
 public:
  /// @param core_stream name of the Gaussian core's random stream (the other streams are
  ///        "sensors.gps.tail", ".multipath", ".float" and ".dropout")
  GpsSensor(const GpsErrorOptions& options, bool noise, std::uint64_t seed,
            std::string_view core_stream = "sensors.gps.core");

  /// The fix at t_s for the true antenna position, dt_s after the previous fix.
  GpsFix measure(const Eigen::Vector2d& p_true_m, double t_s, double dt_s);

 private:
  GpsErrorOptions options_;
  bool noise_;
  RandomStream core_rng_, tail_rng_, multipath_rng_, float_rng_, dropout_rng_;
  Eigen::Vector2d multipath_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d float_bias_m_ = Eigen::Vector2d::Zero();
  double float_left_s_ = 0.0;
  double dropout_left_s_ = 0.0;
  Eigen::Vector2d last_valid_m_ = Eigen::Vector2d::Zero();
  bool have_fix_ = false;
  GpsFix last_fix_;  // what a stale receiver repeats
  bool have_stale_source_ = false;
};

}  // namespace ft
