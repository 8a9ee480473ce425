#pragma once
// The metrics of a run (docs/design.md, section 9), computed from the record alone, so that they
// can be recomputed from samples.csv. Every metric is taken over the scoring window
// t >= scoring_start_s; the approach before it is reported apart.

#include <limits>
#include <string>
#include <vector>

#include "controller/reference.h"
#include "engine/recorder.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// mean, RMS, 95th percentile (linear interpolation between order statistics) and max of a set;
/// NaN (written as null) when the set is empty.
struct ErrorStats {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double rms = std::numeric_limits<double>::quiet_NaN();
  double p95 = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  int count = 0;
};

ErrorStats errorStats(std::vector<double> values);
/// q-quantile (0..1) by linear interpolation between order statistics of sorted values.
double quantileSorted(const std::vector<double>& sorted, double q);

struct SegmentStats {
  ErrorStats all, strips, headlands;
};

/// Mean and (population) standard deviation of a signed quantity; NaN when the set is empty.
struct SignedStats {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  int count = 0;
};
SignedStats signedStats(const std::vector<double>& values);

struct SegmentSignedStats {
  SignedStats all, strips, headlands;
};

struct PhaseStats {
  double mean = 0, p50 = 0, p99 = 0, max = 0;
  int count = 0;
};
PhaseStats phaseStats(std::vector<double> values_us);

/// Per-sample quantities derived from the record and the reference (columns of samples.csv).
struct SampleDerived {
  Segment segment = Segment::kApproach;
  ReferencePoint ref;
  double time_error_true_m = 0, time_error_est_m = 0, cross_track_true_m = 0;
  /// The true time-based error in the reference's frame at t: along its tangent (+ = ahead of
  /// the reference point, - = lagging) and along its left normal (+ = left of it) [m].
  double along_track_true_m = 0, lateral_true_m = 0;
};

struct MetricsOptions {
  double scoring_start_s = 15.0;
  double param_min = 0.0;  ///< lower physical bound of kappa, mu
  double param_max = 1.0;  ///< upper physical bound of kappa, mu
  double steer_angle_max_rad = 35.0 * M_PI / 180.0;
  double steer_rate_max_radps = 35.0 * M_PI / 180.0;
  double mu_min_steer_rad = kMuMinSteerAngle_rad;  ///< mu scored only where |delta| > this [rad]
  double kappa_min_speed_mps = 0.2;                ///< kappa_mean counts only while u1 exceeds this
  double cross_track_window_m = 5.0;  ///< nearest-point search window around the progress
  /// Window of the smoothed true kappa that kappa_mae_strips_window compares with: the MHE's
  /// window (M Ts), over which it estimates one kappa [s].
  double kappa_window_s = 3.0;
};

struct RunMetrics {
  SegmentStats time_error_true, time_error_est, cross_track_true;
  /// The true time-based error split into a lag (along the reference) and an offset (across it):
  /// their means are biases, their spreads the rest.
  SegmentSignedStats along_track_true, lateral_true;
  double approach_duration_s = 0, approach_max_m = 0;
  double beta_rmse_rad = 0, kappa_rmse = 0;
  /// Mean |kappa_hat - kappa_true| over the scored strip samples, against the true kappa of the
  /// sample interval, and against its distance-weighted mean over the last kappa_window_s (the
  /// quantity a window estimator estimates; the interval value jitters with every bump).
  double kappa_mae_strips = std::numeric_limits<double>::quiet_NaN();
  double kappa_mae_strips_window = std::numeric_limits<double>::quiet_NaN();
  double mu_rmse_turns = std::numeric_limits<double>::quiet_NaN();
  int param_bound_violations = 0;
  double param_max_excess = 0;  ///< farthest an estimate left [param_min, param_max]
  double truth_kappa_mean = std::numeric_limits<double>::quiet_NaN();
  double truth_mu_mean_turns = std::numeric_limits<double>::quiet_NaN();
  int steering_angle_violations = 0;    ///< samples with |true delta| beyond the bound
  int plan_steer_angle_violations = 0;  ///< plans with a node beyond the bound (slack > 0)
  int plan_steer_rate_violations = 0;   ///< plans with |u2| beyond the bound
  int qp_failures = 0;                  ///< samples whose NMPC QP did not solve
  bool safe_stop = false;
  std::vector<SampleDerived> derived;
  std::vector<std::string> notes;  ///< reasons for null metrics and notable events
};

RunMetrics computeMetrics(const std::vector<SampleRecord>& samples, const Reference& reference,
                          const MetricsOptions& options);

/// Smallest signed difference a - b of two headings, in (-pi, pi]; only for scoring.
double headingDifference(double a, double b);

}  // namespace ft
