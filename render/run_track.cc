#include "render/run_track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/angles.h"

namespace ft {
namespace {

/// Cubic Hermite between (t0, y0) and (t1, y1) with slopes m0, m1, at t.
double hermite(double t0, double t1, double y0, double y1, double m0, double m1, double t) {
  const double h = t1 - t0, s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * y1 +
         (s3 - s2) * h * m1;
}

/// The slope of a sampled channel at sample i: central difference, one-sided at the ends.
template <class Get>
double slope(const std::vector<double>& t, std::size_t i, Get y) {
  const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, t.size() - 1);
  return (y(b) - y(a)) / (t[b] - t[a]);
}

}  // namespace

RunTrack RunTrack::fromSamples(const CsvTable& s) {
  RunTrack r;
  r.t_s = s.increasingNumbers("t_s");
  auto points = [&](const char* x, const char* y) {
    const std::vector<double> xs = s.boundedNumbers(x, kRecordCoordinateLimit_m),
                              ys = s.boundedNumbers(y, kRecordCoordinateLimit_m);
    std::vector<Eigen::Vector2d> p(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) p[i] = Eigen::Vector2d(xs[i], ys[i]);
    return p;
  };
  r.p_W_true = points("true_x_m", "true_y_m");
  r.p_W_est = points("est_x_m", "est_y_m");
  r.p_W_ref = points("ref_x_m", "ref_y_m");
  // A GPS fix is a sensor reading, which a fault may make non-finite: such a fix is drawn as
  // invalid (at the true position) rather than refused.
  const std::vector<double> gx = s.numbers("meas_gps_x_m"), gy = s.numbers("meas_gps_y_m");
  const std::vector<double> valid = s.numbers("gps_valid");
  for (std::size_t i = 0; i < gx.size(); ++i) {
    const bool usable =
        std::abs(gx[i]) <= kRecordCoordinateLimit_m && std::abs(gy[i]) <= kRecordCoordinateLimit_m;
    r.p_W_gps.push_back(usable ? Eigen::Vector2d(gx[i], gy[i]) : r.p_W_true[i]);
    r.gps_valid.push_back(usable && valid[i] != 0.0 ? 1 : 0);
  }
  r.heading_rad = s.boundedNumbers("true_heading_rad", kRecordCoordinateLimit_m);
  r.steer_rad = s.boundedNumbers("true_delta_rad", kRecordCoordinateLimit_m);
  r.kappa_hat = s.numbers("est_kappa");
  r.mu_hat = s.numbers("est_mu");
  r.error_true_m = s.numbers("time_error_true_m");
  r.error_est_m = s.numbers("time_error_est_m");
  r.finish();
  return r;
}

void RunTrack::finish() {
  const std::size_t n = t_s.size();
  if (n < 2) {
    throw std::runtime_error("run track: a video needs at least two samples, found " +
                             std::to_string(n));
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!(t_s[i] > t_s[i - 1])) {
      throw std::runtime_error("run track: sample times must increase, found t_s " +
                               std::to_string(t_s[i]) + " after " + std::to_string(t_s[i - 1]));
    }
  }
  for (const std::size_t m :
       {p_W_true.size(), p_W_est.size(), p_W_ref.size(), p_W_gps.size(), gps_valid.size(),
        heading_rad.size(), steer_rad.size(), kappa_hat.size(), mu_hat.size(), error_true_m.size(),
        error_est_m.size()}) {
    if (m != n) throw std::logic_error("run track: channels differ in length");
  }
  for (std::size_t i = 1; i < n; ++i) {
    heading_rad[i] = heading_rad[i - 1] + wrapPi(heading_rad[i] - heading_rad[i - 1]);
  }
  travel_m.assign(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    travel_m[i] = travel_m[i - 1] + (p_W_true[i] - p_W_true[i - 1]).norm();
  }
}

std::size_t RunTrack::intervalAt(double t) const {
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const std::size_t k = it == t_s.begin() ? 0 : static_cast<std::size_t>(it - t_s.begin()) - 1;
  return std::min(k, t_s.size() - 2);
}

TrackState RunTrack::at(double t) const {
  t = std::clamp(t, startTime(), endTime());
  const std::size_t k = intervalAt(t);
  const double t0 = t_s[k], t1 = t_s[k + 1], a = (t - t0) / (t1 - t0);
  auto spline = [&](auto get) {
    return hermite(t0, t1, get(k), get(k + 1), slope(t_s, k, get), slope(t_s, k + 1, get), t);
  };
  auto lerp = [&](const std::vector<double>& v) { return v[k] + a * (v[k + 1] - v[k]); };
  TrackState s;
  s.k = k;
  s.p_W_true = Eigen::Vector2d(spline([&](std::size_t i) { return p_W_true[i].x(); }),
                               spline([&](std::size_t i) { return p_W_true[i].y(); }));
  s.heading_rad = spline([&](std::size_t i) { return heading_rad[i]; });
  s.steer_rad = lerp(steer_rad);
  s.travel_m = lerp(travel_m);
  s.p_W_est = p_W_est[k] + a * (p_W_est[k + 1] - p_W_est[k]);
  s.kappa_hat = lerp(kappa_hat);
  s.mu_hat = lerp(mu_hat);
  s.error_true_m = lerp(error_true_m);
  s.error_est_m = lerp(error_est_m);
  return s;
}

}  // namespace ft
