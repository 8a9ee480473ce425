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

/// Slack of the time and bound comparisons against rounding.
constexpr double kTol = 1e-9;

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

double rms(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

/// Prefix sums over the samples of the distance driven at true kappa, |kappa u1| dt, and of
/// kappa times it: the distance-weighted true kappa over any window of samples in O(1).
struct DrivenDistance {
  std::vector<double> dist, kappa_dist;

  explicit DrivenDistance(const std::vector<SampleRecord>& samples)
      : dist(samples.size() + 1, 0.0), kappa_dist(samples.size() + 1, 0.0) {
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const SampleRecord& r = samples[k];
      const double dt = k > 0 ? r.t_s - samples[k - 1].t_s : 0.0;
      const double d =
          std::isfinite(r.truth.kappa) ? std::abs(r.truth.kappa * r.truth.u1_mps) * dt : 0.0;
      dist[k + 1] = dist[k] + d;
      kappa_dist[k + 1] = kappa_dist[k] + (d > 0 ? r.truth.kappa * d : 0.0);
    }
  }
};

/// Whether sample r is in the scoring window.
bool isScored(const SampleRecord& r, const MetricsOptions& o) {
  return r.t_s >= o.scoring_start_s - kTol;
}

/// Sample r's errors against the reference at its time, and its cross-track distance from the
/// path near s_progress (which it advances).
SampleDerived deriveSample(const SampleRecord& r, const Reference& reference,
                           const MetricsOptions& o, double& s_progress) {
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
  d.segment = isScored(r, o) ? d.ref.segment : Segment::kApproach;
  return d;
}

/// The running sums over the scored samples, and the metrics they give.
class ScoredSums {
 public:
  ScoredSums(const std::vector<SampleRecord>& samples, const MetricsOptions& o)
      : samples_(samples), o_(o), driven_(samples) {}

  /// Adds sample k, scored, with its derived values d.
  void add(std::size_t k, const SampleDerived& d) {
    const SampleRecord& r = samples_[k];
    e_true_.add(d.segment, d.time_error_true_m);
    e_est_.add(d.segment, d.time_error_est_m);
    xte_.add(d.segment, d.cross_track_true_m);
    along_.add(d.segment, d.along_track_true_m);
    lateral_.add(d.segment, d.lateral_true_m);
    beta_err_.push_back(headingDifference(r.estimate.x(Ix::beta), r.truth.x(Ix::beta)));
    kappa_err_.push_back(r.estimate.p(Ix::p_kappa) - r.truth.kappa);
    addKappaWindow(k, d);
    const bool turning = std::abs(r.truth.x(Ix::delta)) > o_.mu_min_steer_rad;
    if (turning && std::isfinite(r.truth.mu)) {
      mu_err_.push_back(r.estimate.p(Ix::p_mu) - r.truth.mu);
      mu_sum_ += r.truth.mu;
      ++mu_count_;
    }
    // kappa_mean: distance-weighted over the scored window while the wheels drive.
    if (r.truth.u1_mps > o_.kappa_min_speed_mps && k > 0) {
      const double dist = r.truth.kappa * r.truth.u1_mps * (r.t_s - samples_[k - 1].t_s);
      kappa_num_ += r.truth.kappa * dist;
      kappa_den_ += dist;
    }
  }

  /// Writes the metrics of the sums into m, with a note for each that has no samples.
  void finish(RunMetrics& m) const {
    m.time_error_true = e_true_.stats();
    m.time_error_est = e_est_.stats();
    m.cross_track_true = xte_.stats();
    m.along_track_true = along_.signedStats();
    m.lateral_true = lateral_.signedStats();
    m.beta_rmse_rad = rms(beta_err_);
    m.kappa_rmse = rms(kappa_err_);
    if (kappa_strip_count_ > 0) {
      m.kappa_mae_strips = kappa_abs_sum_ / kappa_strip_count_;
      m.kappa_mae_strips_window = kappa_abs_window_sum_ / kappa_strip_count_;
    }
    m.mu_rmse_turns = rms(mu_err_);
    if (mu_err_.empty())
      m.notes.push_back("estimation.mu_rmse_turns: no scored sample with |delta| > 10 deg");
    if (kappa_den_ > 0) {
      m.truth_kappa_mean = kappa_num_ / kappa_den_;
    } else {
      m.notes.push_back("truth.kappa_mean: the wheels never drove in the scoring window");
    }
    if (mu_count_ > 0) {
      m.truth_mu_mean_turns = mu_sum_ / mu_count_;
    } else {
      m.notes.push_back("truth.mu_mean_turns: no scored sample with |delta| > 10 deg");
    }
    if (e_true_.all.empty()) m.notes.push_back("tracking: the run ends before the scoring window");
    if (e_true_.headlands.empty()) m.notes.push_back("tracking.*.headlands: no headland sample");
  }

 private:
  /// The kappa errors of a strip sample, against its own true kappa and against the
  /// distance-weighted true kappa of the last kappa_window_s.
  void addKappaWindow(std::size_t k, const SampleDerived& d) {
    const SampleRecord& r = samples_[k];
    while (window_first_ < k && r.t_s - samples_[window_first_].t_s > o_.kappa_window_s + kTol)
      ++window_first_;
    const double wdist = driven_.dist[k + 1] - driven_.dist[window_first_ + 1];
    if (d.segment == Segment::kStrip && std::isfinite(r.truth.kappa) && wdist > 0.0) {
      const double kappa_window =
          (driven_.kappa_dist[k + 1] - driven_.kappa_dist[window_first_ + 1]) / wdist;
      kappa_abs_sum_ += std::abs(r.estimate.p(Ix::p_kappa) - r.truth.kappa);
      kappa_abs_window_sum_ += std::abs(r.estimate.p(Ix::p_kappa) - kappa_window);
      ++kappa_strip_count_;
    }
  }

  const std::vector<SampleRecord>& samples_;
  const MetricsOptions& o_;
  const DrivenDistance driven_;
  Collector e_true_, e_est_, xte_, along_, lateral_;
  std::vector<double> beta_err_, kappa_err_, mu_err_;
  double kappa_abs_sum_ = 0, kappa_abs_window_sum_ = 0;
  int kappa_strip_count_ = 0;
  std::size_t window_first_ = 0;
  double kappa_num_ = 0, kappa_den_ = 0, mu_sum_ = 0;
  int mu_count_ = 0;
};

/// Counts sample r's bound violations, QP failures and safe stop into m.
void countViolations(const SampleRecord& r, const MetricsOptions& o, RunMetrics& m) {
  // The estimator's own (unclamped) parameters: the EKF's safety clamp must not hide them.
  for (int j = 0; j < kNp; ++j) {
    const double pj = r.estimator.p_raw(j);
    const double excess = std::max(o.param_min - pj, pj - o.param_max);
    if (excess > kTol) {
      ++m.param_bound_violations;
      m.param_max_excess = std::max(m.param_max_excess, excess);
      break;
    }
  }
  if (std::abs(r.truth.x(Ix::delta)) > o.steer_angle_max_rad + 1e-6) ++m.steering_angle_violations;
  if (r.controller.plan_max_abs_delta_rad > o.steer_angle_max_rad + 1e-6)
    ++m.plan_steer_angle_violations;
  if (r.controller.plan_max_abs_u2_radps > o.steer_rate_max_radps + 1e-9)
    ++m.plan_steer_rate_violations;
  if (r.controller.fallback) ++m.qp_failures;
  m.safe_stop = m.safe_stop || r.controller.safe_stop;
}

}  // namespace

RunMetrics computeMetrics(const std::vector<SampleRecord>& samples, const Reference& reference,
                          const MetricsOptions& o) {
  RunMetrics m;
  ScoredSums sums(samples, o);
  double s_progress = 0.0;
  m.derived.reserve(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const SampleRecord& r = samples[k];
    const SampleDerived d = deriveSample(r, reference, o, s_progress);
    if (!isScored(r, o)) {
      m.approach_max_m = std::max(m.approach_max_m, d.time_error_true_m);
      m.approach_duration_s = r.t_s;
    } else {
      sums.add(k, d);
    }
    countViolations(r, o, m);
    m.derived.push_back(d);
  }
  sums.finish(m);
  if (m.safe_stop) m.notes.push_back("the NMPC failed repeatedly and stopped the tractor");
  return m;
}

}  // namespace ft
