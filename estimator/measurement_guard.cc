#include "estimator/measurement_guard.h"

#include <cmath>

namespace ft {
namespace {

/// v if finite, else the last finite value; counts the rejections.
double guarded(double v, double& last, int& rejected) {
  if (std::isfinite(v)) {
    last = v;
    return v;
  }
  ++rejected;
  return last;
}

bool finite(const Estimate& e) {
  return e.x.allFinite() && e.p.allFinite() && std::isfinite(e.u1_hat_mps);
}

}  // namespace

MeasurementGuard::MeasurementGuard(std::unique_ptr<Estimator> inner, const GpsGateOptions& gate)
    : inner_(std::move(inner)), gate_(gate) {
  last_estimate_.valid = false;
}

bool MeasurementGuard::gateHoldsOut(const Measurement& y) {
  if (gate_.step_m <= 0.0 || !std::isfinite(y.u1_mps)) return false;
  const double dt_s = y.t_s - prev_fix_t_s_;
  // Nothing to compare with before a valid estimate (the start, or after a non-finite one).
  if (have_prev_fix_ && last_estimate_.valid) {
    const double psi = last_estimate_.x(2);
    const Eigen::Vector2d heading(std::cos(psi), std::sin(psi));
    const bool jumped = !jump_W_m_.isZero();
    if (dt_s <= gate_.adjacent_s) {
      // The step between consecutive fixes less the odometry over it (the antenna turns with the
      // tractor, d ω dt: centimetres); beyond step_m the fix jumped, or jumped back.
      const Eigen::Vector2d odometry = last_estimate_.p(0) * y.u1_mps * dt_s * heading;
      const Eigen::Vector2d step = y.gps_W_m - prev_fix_W_m_ - odometry;
      if (step.norm() > gate_.step_m) jump_W_m_ += step;
    } else if (jumped) {
      // A gap in the fixes: the antenna driven on from the last estimate with the measured wheel
      // speed (Eq. 6's GPS rows) decides whether the jump is over.
      const double ds_m = last_estimate_.p(0) * y.u1_mps * (y.t_s - last_t_s_);
      const Eigen::Vector2d predicted =
          last_estimate_.x.head<2>() + (ds_m - gate_.antenna_offset_m) * heading;
      if ((y.gps_W_m - predicted).norm() < (y.gps_W_m - jump_W_m_ - predicted).norm())
        jump_W_m_.setZero();
    }
    // Steps that cancel (a jump and its way back) leave noise: under half a step is none.
    if (jump_W_m_.norm() < 0.5 * gate_.step_m) jump_W_m_.setZero();
    if (!jumped && !jump_W_m_.isZero()) jump_since_s_ = y.t_s;
    if (!jump_W_m_.isZero() && y.t_s - jump_since_s_ > gate_.max_hold_s) jump_W_m_.setZero();
  }
  prev_fix_W_m_ = y.gps_W_m;
  prev_fix_t_s_ = y.t_s;
  have_prev_fix_ = true;
  return !jump_W_m_.isZero();
}

Estimate MeasurementGuard::estimate(const Measurement& y) {
  rejected_ = 0;
  gated_ = false;
  Measurement c = y;
  if (c.gps_W_m.allFinite()) {
    last_finite_.gps_W_m = c.gps_W_m;
  } else {
    ++rejected_;
    c.gps_W_m = last_finite_.gps_W_m;
    c.gps_valid = false;
  }
  if (c.gps_valid && gateHoldsOut(c)) {
    gated_ = true;
    c.gps_valid = false;
  }
  c.delta_rad = guarded(c.delta_rad, last_finite_.delta_rad, rejected_);
  c.u1_mps = guarded(c.u1_mps, last_finite_.u1_mps, rejected_);
  c.u2_radps = guarded(c.u2_radps, last_finite_.u2_radps, rejected_);
  // A non-finite IMU sample is not used at all: the tilt filter would carry it for good.
  if (c.imu_valid && !(c.gyro_B_radps.allFinite() && c.accel_B_mps2.allFinite())) {
    ++rejected_;
    c.imu_valid = false;
    c.gyro_B_radps.setZero();
    c.accel_B_mps2.setZero();
  }
  last_t_s_ = c.t_s;
  Estimate e = inner_->estimate(c);
  if (!finite(e)) {
    e = last_estimate_;
    e.valid = false;
  } else {
    last_estimate_ = e;
  }
  return e;
}

EstimatorHealth MeasurementGuard::health() const {
  EstimatorHealth h = inner_->health();
  h.rejected_readings = rejected_;
  h.gps_fix_gated = gated_;
  return h;
}

std::vector<KeySpec> gpsGateKeys() {
  using namespace keys;
  // clang-format off
  return {
    real("gps_gate.step_m", "m", 1.0, closed(0, 1e4), "GPS jump gate, every estimator: a step between consecutive fixes this much beyond the wheel-speed odometry is a jump, and the fixes are held out as invalid until it jumps back; 0 = no gate"),
    real("gps_gate.max_hold_s", "s", 10.0, closed(0, 3600), "GPS jump gate: after holding out the fixes of one jump this long, the gate believes them again"),
  };
  // clang-format on
}

GpsGateOptions gpsGateOptionsFrom(const ScenarioReader& sc) {
  GpsGateOptions o;
  o.step_m = sc.getDouble("gps_gate.step_m");
  o.max_hold_s = sc.getDouble("gps_gate.max_hold_s");
  o.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  return o;
}
}  // namespace ft
