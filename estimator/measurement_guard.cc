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

MeasurementGuard::MeasurementGuard(std::unique_ptr<Estimator> inner) : inner_(std::move(inner)) {
  last_estimate_.valid = false;
}

Estimate MeasurementGuard::estimate(const Measurement& y) {
  rejected_ = 0;
  Measurement c = y;
  if (c.gps_W_m.allFinite()) {
    last_finite_.gps_W_m = c.gps_W_m;
  } else {
    ++rejected_;
    c.gps_W_m = last_finite_.gps_W_m;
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
  return h;
}

}  // namespace ft
