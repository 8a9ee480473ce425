#include "experiments/metrics.h"

#include <algorithm>
#include <cmath>

#include "engine/angles.h"

namespace ft {

double quantileSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return sorted[lo] + f * (sorted[hi] - sorted[lo]);
}

ErrorStats errorStats(std::vector<double> v) {
  ErrorStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0, sum2 = 0;
  for (double x : v) {
    sum += x;
    sum2 += x * x;
  }
  s.mean = sum / v.size();
  s.rms = std::sqrt(sum2 / v.size());
  s.p95 = quantileSorted(v, 0.95);
  s.max = v.back();
  return s;
}

PhaseStats phaseStats(std::vector<double> v) {
  PhaseStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / v.size();
  s.p50 = quantileSorted(v, 0.5);
  s.p99 = quantileSorted(v, 0.99);
  s.max = v.back();
  return s;
}

SignedStats signedStats(const std::vector<double>& values) {
  SignedStats s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  for (double x : values) sum += x;
  s.mean = sum / values.size();
  double sq = 0;
  for (double x : values) sq += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(sq / values.size());
  return s;
}

double headingDifference(double a, double b) {
  double d = wrapPi(a - b);
  if (d <= -M_PI) d += 2.0 * M_PI;
  return d;
}

namespace {

struct Collector {
  std::vector<double> all, strips, headlands;
  void add(Segment s, double v) {
    all.push_back(v);
    (s == Segment::kHeadland ? headlands : strips).push_back(v);
  }
  SegmentStats stats() const {
    return {errorStats(all), errorStats(strips), errorStats(headlands)};
  }
  SegmentSignedStats signedStats() const {
    return {ft::signedStats(all), ft::signedStats(strips), ft::signedStats(headlands)};
  }
};

}  // namespace

RunMetrics computeMetrics(const std::vector<SampleRecord>& samples, const Reference& reference,
                          const MetricsOptions& o) {
  RunMetrics m;
  Collector e_true, e_est, xte, along, lateral;
  std::vector<double> beta_err, kappa_err, mu_err;
  double kappa_abs_sum = 0, kappa_abs_window_sum = 0;
  int kappa_strip_count = 0;
  // Distance-weighted true kappa over the last kappa_window_s, by prefix sums over the samples.
  std::vector<double> dist_prefix(samples.size() + 1, 0.0), kdist_prefix(samples.size() + 1, 0.0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const SampleRecord& r = samples[k];
    const double dt = k > 0 ? r.t_s - samples[k - 1].t_s : 0.0;
    const double dist =
        std::isfinite(r.truth.kappa) ? std::abs(r.truth.kappa * r.truth.u1_mps) * dt : 0.0;
    dist_prefix[k + 1] = dist_prefix[k] + dist;
    kdist_prefix[k + 1] = kdist_prefix[k] + (dist > 0 ? r.truth.kappa * dist : 0.0);
  }
  std::size_t window_first = 0;
  double kappa_num = 0, kappa_den = 0, mu_sum = 0;
  int mu_count = 0;
  double s_progress = 0.0;
  const double tol = 1e-9;
  m.derived.reserve(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const SampleRecord& r = samples[k];
    SampleDerived d;
    d.ref = reference.at(r.t_s);
    const Eigen::Vector2d p_true = r.truth.x.head<2>(), p_est = r.estimate.x.head<2>();
    const Eigen::Vector2d p_ref(d.ref.x_m, d.ref.y_m);
    d.time_error_true_m = (p_true - p_ref).norm();
    d.time_error_est_m = (p_est - p_ref).norm();
    const Eigen::Vector2d tangent(std::cos(d.ref.heading_rad), std::sin(d.ref.heading_rad));
    const Eigen::Vector2d left(-tangent.y(), tangent.x());
    d.along_track_true_m = (p_true - p_ref).dot(tangent);
    d.lateral_true_m = (p_true - p_ref).dot(left);
    const Projection proj = reference.project(p_true, s_progress, o.cross_track_window_m);
    s_progress = proj.s_m;
    d.cross_track_true_m = proj.distance_m;
    const bool scored = r.t_s >= o.scoring_start_s - tol;
    d.segment = scored ? d.ref.segment : Segment::kApproach;

    if (!scored) {
      m.approach_max_m = std::max(m.approach_max_m, d.time_error_true_m);
      m.approach_duration_s = r.t_s;
    } else {
      e_true.add(d.segment, d.time_error_true_m);
      e_est.add(d.segment, d.time_error_est_m);
      xte.add(d.segment, d.cross_track_true_m);
      along.add(d.segment, d.along_track_true_m);
      lateral.add(d.segment, d.lateral_true_m);
      beta_err.push_back(headingDifference(r.estimate.x(Ix::beta), r.truth.x(Ix::beta)));
      kappa_err.push_back(r.estimate.p(Ix::p_kappa) - r.truth.kappa);
      while (window_first < k && r.t_s - samples[window_first].t_s > o.kappa_window_s + tol)
        ++window_first;
      const double wdist = dist_prefix[k + 1] - dist_prefix[window_first + 1];
      if (d.segment == Segment::kStrip && std::isfinite(r.truth.kappa) && wdist > 0.0) {
        const double kappa_window = (kdist_prefix[k + 1] - kdist_prefix[window_first + 1]) / wdist;
        kappa_abs_sum += std::abs(r.estimate.p(Ix::p_kappa) - r.truth.kappa);
        kappa_abs_window_sum += std::abs(r.estimate.p(Ix::p_kappa) - kappa_window);
        ++kappa_strip_count;
      }
      const bool turning = std::abs(r.truth.x(Ix::delta)) > o.mu_min_steer_rad;
      if (turning && std::isfinite(r.truth.mu)) {
        mu_err.push_back(r.estimate.p(Ix::p_mu) - r.truth.mu);
        mu_sum += r.truth.mu;
        ++mu_count;
      }
      // kappa_mean: distance-weighted over the scored window while the wheels drive.
      if (r.truth.u1_mps > o.kappa_min_speed_mps && k > 0) {
        const double dist = r.truth.kappa * r.truth.u1_mps * (r.t_s - samples[k - 1].t_s);
        kappa_num += r.truth.kappa * dist;
        kappa_den += dist;
      }
    }
    // The estimator's own (unclamped) parameters: the EKF's safety clamp must not hide them.
    for (int j = 0; j < kNp; ++j) {
      const double pj = r.estimator.p_raw(j);
      const double excess = std::max(o.param_min - pj, pj - o.param_max);
      if (excess > tol) {
        ++m.param_bound_violations;
        m.param_max_excess = std::max(m.param_max_excess, excess);
        break;
      }
    }
    if (std::abs(r.truth.x(Ix::delta)) > o.steer_angle_max_rad + 1e-6)
      ++m.steering_angle_violations;
    if (r.controller.plan_max_abs_delta_rad > o.steer_angle_max_rad + 1e-6)
      ++m.plan_steer_angle_violations;
    if (r.controller.plan_max_abs_u2_radps > o.steer_rate_max_radps + 1e-9)
      ++m.plan_steer_rate_violations;
    if (r.controller.fallback) ++m.qp_failures;
    m.safe_stop = m.safe_stop || r.controller.safe_stop;
    m.derived.push_back(d);
  }
  m.time_error_true = e_true.stats();
  m.time_error_est = e_est.stats();
  m.cross_track_true = xte.stats();
  m.along_track_true = along.signedStats();
  m.lateral_true = lateral.signedStats();
  auto rms = [](const std::vector<double>& v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s / v.size());
  };
  m.beta_rmse_rad = rms(beta_err);
  m.kappa_rmse = rms(kappa_err);
  if (kappa_strip_count > 0) {
    m.kappa_mae_strips = kappa_abs_sum / kappa_strip_count;
    m.kappa_mae_strips_window = kappa_abs_window_sum / kappa_strip_count;
  }
  m.mu_rmse_turns = rms(mu_err);
  if (mu_err.empty())
    m.notes.push_back("estimation.mu_rmse_turns: no scored sample with |delta| > 10 deg");
  if (kappa_den > 0) {
    m.truth_kappa_mean = kappa_num / kappa_den;
  } else {
    m.notes.push_back("truth.kappa_mean: the wheels never drove in the scoring window");
  }
  if (mu_count > 0) {
    m.truth_mu_mean_turns = mu_sum / mu_count;
  } else {
    m.notes.push_back("truth.mu_mean_turns: no scored sample with |delta| > 10 deg");
  }
  if (e_true.all.empty()) m.notes.push_back("tracking: the run ends before the scoring window");
  if (e_true.headlands.empty()) m.notes.push_back("tracking.*.headlands: no headland sample");
  if (m.safe_stop) m.notes.push_back("the NMPC failed repeatedly and stopped the tractor");
  return m;
}

}  // namespace ft
