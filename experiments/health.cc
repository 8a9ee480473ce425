#include "experiments/health.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace ft {
namespace {

constexpr double kTol = 1e-9;

/// Non-finite values among what the loop computes: the truth (but for mu, undefined by design
/// below 10 deg of steering on the Bullet plant), the estimate, the command and the errors. The
/// measurements are the loop's inputs, and a sensor fault may make them non-finite.
int nonfiniteValues(const SampleRecord& r, const SampleDerived& d) {
  int n = 0;
  auto count = [&](double v) { n += std::isfinite(v) ? 0 : 1; };
  for (int i = 0; i < kNx; ++i) {
    count(r.truth.x(i));
    count(r.estimate.x(i));
  }
  for (int i = 0; i < kNp; ++i) count(r.estimate.p(i));
  count(r.truth.kappa);
  count(r.truth.u1_mps);
  count(r.truth.u2_radps);
  count(r.command.u1_mps);
  count(r.command.u2_radps);
  count(d.time_error_true_m);
  count(d.time_error_est_m);
  count(d.cross_track_true_m);
  return n;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string where(const Stretch& s) {
  std::string w = "traction-limited";
  // 2 % is a climb the drive notices; the pitch is 0 on the kinematic plant.
  if (s.mean_pitch_rad > 0.02) w += " on the climb";
  w += s.segment == Segment::kHeadland ? " in a headland turn" : " on a strip";
  return w + " at t = " + fixed(s.t_start_s, 1) + "–" + fixed(s.t_end_s, 1) + " s";
}

Recovery recoveryOf(const std::vector<SampleRecord>& samples,
                    const std::vector<SampleDerived>& derived, const RunHealth& h,
                    const HealthOptions& o) {
  Recovery r;
  r.fault_end_s = o.fault_end_s;
  if (o.persistent_fault) {
    r.status = Recovery::Status::kPersistent;
    return r;
  }
  if (!std::isfinite(o.fault_end_s)) return r;
  if (!h.safe_stops.empty()) {
    r.status = Recovery::Status::kSafeStop;
    return r;
  }
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (samples[k].t_s < o.fault_end_s - kTol) continue;
    if (derived[k].time_error_true_m < o.recovery_error_m) {
      r.time_s = samples[k].t_s - o.fault_end_s;
      r.status = r.time_s <= o.recovery_window_s + kTol ? Recovery::Status::kRecovered
                                                        : Recovery::Status::kNotRecovered;
      return r;
    }
  }
  const double end = samples.empty() ? 0.0 : samples.back().t_s;
  r.status = end < o.fault_end_s + o.recovery_window_s - kTol ? Recovery::Status::kRunEnded
                                                              : Recovery::Status::kNotRecovered;
  return r;
}

}  // namespace

const char* recoveryStatusName(Recovery::Status s) {
  switch (s) {
    case Recovery::Status::kNoFault:
      return "no_fault";
    case Recovery::Status::kRecovered:
      return "recovered";
    case Recovery::Status::kNotRecovered:
      return "not_recovered";
    case Recovery::Status::kSafeStop:
      return "safe_stop";
    case Recovery::Status::kPersistent:
      return "persistent_fault";
    case Recovery::Status::kRunEnded:
      return "run_ended";
  }
  return "unknown";
}

std::string healthVerdict(const RunHealth& h) {
  std::string v;
  auto add = [&](const std::string& part) { v += (v.empty() ? "" : "; ") + part; };
  for (const SafeStopEvent& e : h.safe_stops) {
    add(std::string("safe stop at t = ") + fixed(e.t_s, 1) + " s: " + safeStopReasonName(e.reason) +
        (e.detail.empty() ? "" : " (" + e.detail + ")"));
  }
  if (std::isfinite(h.reference_restart_s)) {
    add("the reference restarted at t = " + fixed(h.reference_restart_s, 1) + " s, jumping " +
        fixed(h.reference_restart_jump_m, 1) + " m back to its start");
  }
  if (!h.reference_speed_held) {
    add("the reference speed could not be held for " +
        fixed(h.longest_traction_limited.duration_s, 1) +
        " s: " + where(h.longest_traction_limited) + " (worst lag " + fixed(h.worst_lag_m, 2) +
        " m at t = " + fixed(h.worst_lag_t_s, 1) + " s)");
  }
  if (h.nonfinite_values > 0) add(std::to_string(h.nonfinite_values) + " non-finite values");
  if (h.qp_failures > 0) add(std::to_string(h.qp_failures) + " QP failures");
  if (h.estimator_qp_failures > 0)
    add(std::to_string(h.estimator_qp_failures) + " estimator QP failures");
  if (h.readings_rejected > 0)
    add(std::to_string(h.readings_rejected) + " non-finite readings rejected");
  if (h.gps_fixes_gated > 0)
    add(std::to_string(h.gps_fixes_gated) + " GPS fixes held out by the jump gate");
  if (h.estimate_invalid_s > kTol)
    add("estimate untrusted for " + fixed(h.estimate_invalid_s, 1) + " s");
  if (h.gps_invalid_s > kTol) add("GPS invalid for " + fixed(h.gps_invalid_s, 1) + " s");
  if (h.recovery.status == Recovery::Status::kRecovered ||
      h.recovery.status == Recovery::Status::kNotRecovered) {
    add("error back below the recovery limit " + fixed(h.recovery.time_s, 1) +
        " s after the last fault ended at t = " + fixed(h.recovery.fault_end_s, 1) + " s");
  }
  const bool healthy = h.safe_stops.empty() && h.reference_speed_held && h.nonfinite_values == 0;
  return (healthy ? "healthy: the reference speed was held" + (v.empty() ? "" : "; " + v) : v);
}

RunHealth computeHealth(const std::vector<SampleRecord>& samples,
                        const std::vector<SampleDerived>& derived, const Reference& reference,
                        const HealthOptions& o) {
  RunHealth h;
  const double Ts = o.sample_period_s;
  bool seen_valid = false;
  Stretch current;
  double pitch_sum = 0.0;
  int current_n = 0;
  auto close = [&](double t_end) {
    if (current_n == 0) return;
    current.t_end_s = t_end;
    current.duration_s = current_n * Ts;
    current.mean_pitch_rad = pitch_sum / current_n;
    current.segment = reference.at(0.5 * (current.t_start_s + current.t_end_s)).segment;
    if (current.duration_s > h.longest_traction_limited.duration_s + kTol)
      h.longest_traction_limited = current;
    current = Stretch{};
    current_n = 0;
    pitch_sum = 0.0;
  };
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const SampleRecord& r = samples[k];
    const SampleDerived& d = derived[k];
    h.nonfinite_values += nonfiniteValues(r, d);
    if (!r.y.gps_valid) h.gps_invalid_s += Ts;
    seen_valid = seen_valid || r.estimate.valid;
    if (seen_valid && !r.estimate.valid) h.estimate_invalid_s += Ts;
    if (r.estimate.valid && r.estimator.qp_status != 0) ++h.estimator_qp_failures;
    if (r.controller.fallback) ++h.qp_failures;
    h.readings_rejected += r.estimator.rejected_readings;
    if (r.estimator.gps_fix_gated) ++h.gps_fixes_gated;
    if (r.safe_stop != SafeStopReason::kNone && h.safe_stops.empty())
      h.safe_stops.push_back({r.t_s, r.safe_stop, {}});
    // After a safe stop the tractor stands by design: its lag is no longer a tracking figure.
    if (r.safe_stop != SafeStopReason::kNone && k > 0) close(samples[k - 1].t_s);
    if (r.t_s < o.scoring_start_s - kTol || k == 0 || r.safe_stop != SafeStopReason::kNone)
      continue;

    const bool at_bound = r.command.u1_mps >= o.speed_max_mps - o.bound_tolerance_mps;
    const double ground_speed =
        (r.truth.x.head<2>() - samples[k - 1].truth.x.head<2>()).norm() / Ts;
    const bool limited = at_bound && ground_speed < d.ref.speed_mps - o.speed_margin_mps;
    if (at_bound) h.speed_limited_s += Ts;
    if (limited) {
      h.traction_limited_s += Ts;
      if (current_n == 0) current.t_start_s = r.t_s;
      ++current_n;
      pitch_sum += r.truth.pitch_rad;
    } else {
      close(samples[k - 1].t_s);
    }
    const double lag = -d.along_track_true_m;
    if (std::isfinite(lag) && lag > h.worst_lag_m) {
      h.worst_lag_m = lag;
      h.worst_lag_t_s = r.t_s;
    }
  }
  if (!samples.empty()) close(samples.back().t_s);
  h.reference_speed_held = h.longest_traction_limited.duration_s < o.hold_s - kTol;
  const double restart_s = reference.restart_s();
  if (std::isfinite(restart_s) && !samples.empty() && restart_s <= samples.back().t_s + kTol) {
    // Where the time-based point was just before the restart, against where it went.
    const ReferencePoint before = reference.at(std::nextafter(restart_s, -std::numeric_limits<double>::infinity()));
    const ReferencePoint& start = reference.points().front();
    h.reference_restart_s = restart_s;
    h.reference_restart_jump_m = std::hypot(before.x_m - start.x_m, before.y_m - start.y_m);
  }
  h.recovery = recoveryOf(samples, derived, h, o);
  h.verdict = healthVerdict(h);
  return h;
}

}  // namespace ft
