#include "vehicle/gps_sensor.h"

#include <cmath>
#include <limits>

#include "vehicle/sensor_fault.h"

namespace ft {
namespace {

// Exponential with mean m, by inversion (1 - u lies in (0, 1]).
double exponential(RandomStream& rng, double mean) { return -mean * std::log(1.0 - rng.uniform()); }

}  // namespace

GpsSensor::GpsSensor(const GpsErrorOptions& options, bool noise, std::uint64_t seed,
                     std::string_view core_stream)
    : options_(options),
      noise_(noise),
      core_rng_(seed, core_stream),
      tail_rng_(seed, "sensors.gps.tail"),
      multipath_rng_(seed, "sensors.gps.multipath"),
      float_rng_(seed, "sensors.gps.float"),
      dropout_rng_(seed, "sensors.gps.dropout") {
  multipath_m_ = Eigen::Vector2d(multipath_rng_.normal(), multipath_rng_.normal()) *
                 options_.multipath_sigma_m;
}

GpsFix GpsSensor::measure(const Eigen::Vector2d& p_true_m, double t_s, double dt_s) {
  const GpsErrorOptions& o = options_;
  // Every stream draws the same count every fix, whatever the options and the state.
  const double n0 = core_rng_.normal(), n1 = core_rng_.normal();
  const double u_tail = tail_rng_.uniform();
  const double m0 = multipath_rng_.normal(), m1 = multipath_rng_.normal();
  const double u_float = float_rng_.uniform(), d_float = exponential(float_rng_, 1.0);
  const double b0 = float_rng_.normal(), b1 = float_rng_.normal();
  const double u_drop = dropout_rng_.uniform(), d_drop = exponential(dropout_rng_, 1.0);

  const double phi = std::exp(-dt_s / o.multipath_tau_s);
  multipath_m_ = phi * multipath_m_ +
                 std::sqrt(1.0 - phi * phi) * o.multipath_sigma_m * Eigen::Vector2d(m0, m1);

  float_left_s_ -= dt_s;
  if (float_left_s_ <= 0.0 && u_float < o.float_rate_per_s * dt_s) {
    float_left_s_ = d_float * o.float_duration_mean_s;
    float_bias_m_ = o.float_sigma_m * Eigen::Vector2d(b0, b1);
  }
  dropout_left_s_ -= dt_s;
  if (dropout_left_s_ <= 0.0 && u_drop < o.dropout_rate_per_s * dt_s) {
    dropout_left_s_ = d_drop * o.dropout_duration_mean_s;
  }

  GpsFix fix;
  fix.float_solution = float_left_s_ > 0.0;
  const bool scheduled = o.dropout_start_s >= 0.0 && t_s >= o.dropout_start_s - 1e-9 &&
                         t_s < o.dropout_start_s + o.dropout_duration_s - 1e-9;
  fix.valid = !((noise_ && dropout_left_s_ > 0.0) || scheduled);
  if (noise_ && o.position_error) {
    const double scale = u_tail < o.tail_probability ? o.tail_scale : 1.0;
    fix.error_m = scale * o.sigma_m * Eigen::Vector2d(n0, n1) + multipath_m_;
    if (fix.float_solution) fix.error_m += float_bias_m_;
  }
  if (fix.valid || !have_fix_) {
    last_valid_m_ = p_true_m + fix.error_m;
    have_fix_ = true;
  }
  fix.position_m = last_valid_m_;
  if (!fix.valid) fix.error_m.setZero();
  fix.stamp_s = t_s;
  // The scheduled faults act on the fix the receiver reports; the streams above drew as always.
  if (inFaultWindow(t_s, o.float_start_s, o.float_episode_s) ||
      inFaultWindow(t_s, o.jump_start_s, o.jump_duration_s)) {
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    if (inFaultWindow(t_s, o.float_start_s, o.float_episode_s)) {
      offset += Eigen::Vector2d(o.float_bias_x_m, o.float_bias_y_m);
      fix.float_solution = true;
    }
    if (inFaultWindow(t_s, o.jump_start_s, o.jump_duration_s))
      offset += Eigen::Vector2d(o.jump_x_m, o.jump_y_m);
    if (fix.valid) {
      fix.position_m += offset;
      fix.error_m += offset;
    }
  }
  if (inFaultWindow(t_s, o.stale_start_s, o.stale_duration_s) && have_stale_source_) {
    return last_fix_;
  }
  if (inFaultWindow(t_s, o.nonfinite_start_s, o.nonfinite_duration_s)) {
    fix.position_m.setConstant(std::numeric_limits<double>::quiet_NaN());
    fix.error_m = fix.position_m;
    fix.valid = true;
  }
  last_fix_ = fix;
  have_stale_source_ = true;
  return fix;
}

}  // namespace ft
