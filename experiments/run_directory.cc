#include "experiments/run_directory.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include "engine/file_io.h"
#include "engine/measurement_log.h"
#include "experiments/plugin.h"
#include "terrain/terrain.h"

namespace ft {
namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;
using F = SampleColumn::Format;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json statsJson(const ErrorStats& s) {
  return Json{{"mean", number(s.mean)},
              {"rms", number(s.rms)},
              {"p95", number(s.p95)},
              {"max", number(s.max)},
              {"count", s.count}};
}

Json segmentJson(const SegmentStats& s) {
  return Json{{"all", statsJson(s.all)},
              {"strips", statsJson(s.strips)},
              {"headlands", statsJson(s.headlands)}};
}

Json signedJson(const SignedStats& s) {
  return Json{{"mean", number(s.mean)}, {"sd", number(s.sd)}, {"count", s.count}};
}

Json segmentJson(const SegmentSignedStats& s) {
  return Json{{"all", signedJson(s.all)},
              {"strips", signedJson(s.strips)},
              {"headlands", signedJson(s.headlands)}};
}

Json phaseJson(const PhaseStats& s) {
  return Json{{"mean", s.mean}, {"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
}

std::vector<double> column(const std::vector<SampleRecord>& v, double PhaseTimes::*field) {
  std::vector<double> out;
  out.reserve(v.size());
  for (const SampleRecord& r : v) out.push_back(r.times.*field);
  return out;
}

Json trackingJson(const Scenario& sc, const RunMetrics& m) {
  return {{"scoring_start_s", sc.getDouble("scoring.start_s")},
          {"time_error_true_m", segmentJson(m.time_error_true)},
          {"time_error_est_m", segmentJson(m.time_error_est)},
          {"cross_track_true_m", segmentJson(m.cross_track_true)},
          {"along_track_true_m", segmentJson(m.along_track_true)},
          {"lateral_true_m", segmentJson(m.lateral_true)},
          {"approach", {{"duration_s", m.approach_duration_s}, {"max_m", m.approach_max_m}}}};
}

Json stretchJson(const Stretch& s) {
  return Json{{"duration_s", s.duration_s},
              {"t_start_s", number(s.t_start_s)},
              {"t_end_s", number(s.t_end_s)}};
}

Json healthJson(const RunHealth& h) {
  Json stops = Json::array();
  for (const SafeStopEvent& e : h.safe_stops)
    stops.push_back(
        {{"t_s", e.t_s}, {"reason", safeStopReasonName(e.reason)}, {"detail", e.detail}});
  return {{"reference_speed_held", h.reference_speed_held},
          {"speed_limited_s", h.speed_limited_s},
          {"traction_limited_s", h.traction_limited_s},
          {"longest_traction_limited", stretchJson(h.longest_traction_limited)},
          {"worst_lag_m", h.worst_lag_m},
          {"worst_lag_t_s", number(h.worst_lag_t_s)},
          {"gps_invalid_s", h.gps_invalid_s},
          {"estimate_invalid_s", h.estimate_invalid_s},
          {"estimator_qp_failures", h.estimator_qp_failures},
          {"qp_failures", h.qp_failures},
          {"readings_rejected", h.readings_rejected},
          {"gps_fixes_gated", h.gps_fixes_gated},
          {"nonfinite_values", h.nonfinite_values},
          {"safe_stops", stops},
          {"reference_restart",
           {{"t_s", number(h.reference_restart_s)}, {"jump_m", number(h.reference_restart_jump_m)}}},
          {"recovery",
           {{"status", recoveryStatusName(h.recovery.status)},
            {"fault_end_s", number(h.recovery.fault_end_s)},
            {"time_s", number(h.recovery.time_s)}}},
          {"verdict", h.verdict}};
}

Json timingJson(const RunResult& r) {
  Json timing = Json::object();
  const auto& s = r.recorder.samples();
  if (r.estimator_has_phases) {
    timing[r.estimator_name + "_preparation"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::estimator_preparation_us)));
    timing[r.estimator_name + "_estimation"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::estimator_estimation_us)));
  }
  if (r.controller_has_phases) {
    timing[r.controller_name + "_preparation"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::controller_preparation_us)));
    timing[r.controller_name + "_feedback"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::controller_feedback_us)));
  }
  return timing;
}

}  // namespace

// clang-format off
#define FT_COL(name, unit, meaning, format, expr) \
  SampleColumn{name, unit, meaning, format,       \
               [](const SampleRecord& s, const SampleDerived& d) -> double { (void)s; (void)d; return (expr); }}
#define FT_LOOP_COL(name, unit, meaning, format, expr) \
  SampleColumn{name, unit, meaning, format,            \
               [](const SampleRecord& s, const SampleDerived& d) -> double { (void)s; (void)d; return (expr); }, true}
const std::vector<SampleColumn>& sampleColumns() {
  static const std::vector<SampleColumn> columns = {
    FT_COL("t_s", "s", "sample time", F::kTime, s.t_s),
    FT_COL("segment", "", "approach (before scoring.start_s), strip or headland, from the reference at t", F::kSegment, static_cast<double>(d.segment)),
    FT_COL("ref_x_m", "m", "time-based reference position at t, east", F::kReal, d.ref.x_m),
    FT_COL("ref_y_m", "m", "time-based reference position at t, north", F::kReal, d.ref.y_m),
    FT_LOOP_COL("true_x_m", "m", "true rear-axle centre, east", F::kReal, s.truth.x(Ix::x)),
    FT_LOOP_COL("true_y_m", "m", "true rear-axle centre, north", F::kReal, s.truth.x(Ix::y)),
    FT_COL("est_x_m", "m", "estimated rear-axle centre, east", F::kReal, s.estimate.x(Ix::x)),
    FT_COL("est_y_m", "m", "estimated rear-axle centre, north", F::kReal, s.estimate.x(Ix::y)),
    FT_LOOP_COL("true_heading_rad", "rad", "true heading beta, from east towards north, unwrapped", F::kReal, s.truth.x(Ix::beta)),
    FT_COL("est_heading_rad", "rad", "estimated heading", F::kReal, s.estimate.x(Ix::beta)),
    FT_LOOP_COL("true_delta_rad", "rad", "true (bicycle-equivalent) steering angle", F::kReal, s.truth.x(Ix::delta)),
    FT_COL("est_delta_rad", "rad", "estimated steering angle", F::kReal, s.estimate.x(Ix::delta)),
    FT_LOOP_COL("true_kappa", "", "true longitudinal slip factor over the last interval", F::kReal, s.truth.kappa),
    FT_COL("est_kappa", "", "estimated kappa", F::kReal, s.estimate.p(Ix::p_kappa)),
    FT_LOOP_COL("true_mu", "", "true steering slip factor over the last interval (nan where undefined)", F::kReal, s.truth.mu),
    FT_COL("est_mu", "", "estimated mu", F::kReal, s.estimate.p(Ix::p_mu)),
    FT_COL("cmd_u1_mps", "m/s", "commanded wheel speed", F::kReal, s.command.u1_mps),
    FT_COL("cmd_u2_radps", "rad/s", "commanded steering rate", F::kReal, s.command.u2_radps),
    FT_LOOP_COL("true_u1_mps", "m/s", "realized wheel speed over the last interval", F::kReal, s.truth.u1_mps),
    FT_LOOP_COL("true_u2_radps", "rad/s", "realized steering rate over the last interval", F::kReal, s.truth.u2_radps),
    FT_COL("meas_gps_x_m", "m", "GPS antenna fix, east", F::kReal, s.y.gps_W_m(0)),
    FT_COL("meas_gps_y_m", "m", "GPS antenna fix, north", F::kReal, s.y.gps_W_m(1)),
    FT_COL("gps_valid", "", "1 if the fix is valid, 0 in a dropout", F::kInt, s.y.gps_valid ? 1 : 0),
    FT_COL("meas_delta_rad", "rad", "steering potentiometer reading", F::kReal, s.y.delta_rad),
    FT_COL("meas_u1_mps", "m/s", "wheel-speed sensor reading over the last interval", F::kReal, s.y.u1_mps),
    FT_COL("meas_u2_radps", "rad/s", "steering-rate sensor reading over the last interval", F::kReal, s.y.u2_radps),
    FT_LOOP_COL("time_error_true_m", "m", "distance of the true position from the time-based reference", F::kReal, d.time_error_true_m),
    FT_COL("time_error_est_m", "m", "distance of the estimated position from the time-based reference", F::kReal, d.time_error_est_m),
    FT_LOOP_COL("cross_track_true_m", "m", "distance of the true position from the path (windowed nearest point)", F::kReal, d.cross_track_true_m),
    FT_LOOP_COL("qp_status", "", "controller's QP status (0 optimal)", F::kInt, s.controller.qp_status),
    FT_LOOP_COL("qp_iterations", "", "controller's QP iterations", F::kInt, s.controller.qp_iterations),
    FT_LOOP_COL("active_constraints", "", "active constraints of the controller's QP", F::kInt, s.controller.active_constraints),
    FT_LOOP_COL("slack_rad", "rad", "steering-angle slack of the controller's plan", F::kReal, s.controller.slack_rad),
    FT_LOOP_COL("fallback", "", "1 if the shifted previous plan was applied", F::kInt, s.controller.fallback ? 1 : 0),
    FT_COL("est_qp_status", "", "estimator's QP status (0 optimal)", F::kInt, s.estimator.qp_status),
    FT_COL("est_qp_iterations", "", "estimator's QP iterations", F::kInt, s.estimator.qp_iterations),
    FT_COL("est_chi2", "", "weighted residual sum of squares of the estimator's window", F::kReal, s.estimator.chi2),
    FT_LOOP_COL("along_track_true_m", "m", "true time-based error along the reference's tangent (+ ahead)", F::kReal, d.along_track_true_m),
    FT_LOOP_COL("lateral_true_m", "m", "true time-based error along the reference's left normal (+ left)", F::kReal, d.lateral_true_m),
    FT_LOOP_COL("true_roll_rad", "rad", "true chassis roll, + left side up (0 on the kinematic plant)", F::kReal, s.truth.roll_rad),
    FT_LOOP_COL("true_pitch_rad", "rad", "true chassis pitch, + nose up (0 on the kinematic plant)", F::kReal, s.truth.pitch_rad),
  };
  return columns;
}
#undef FT_COL
#undef FT_LOOP_COL
// clang-format on

std::string samplesCsv(const RunResult& r, SampleSource source) {
  const std::vector<SampleColumn>& columns = sampleColumns();
  std::string csv;
  for (std::size_t c = 0; c < columns.size(); ++c)
    csv += (c ? "," : "") + std::string(columns[c].name);
  csv += "\n";
  char field[64];
  const auto& samples = r.recorder.samples();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = columns[c].value(samples[k], r.metrics.derived[k]);
      if (source == SampleSource::kReplay && columns[c].closed_loop_only) {
        if (c) csv += ',';
        csv += "nan";
        continue;
      }
      switch (columns[c].format) {
        case F::kTime:
          std::snprintf(field, sizeof field, "%.3f", v);
          break;
        case F::kSegment:
          std::snprintf(field, sizeof field, "%s", segmentName(static_cast<Segment>(v)));
          break;
        case F::kReal:
          std::snprintf(field, sizeof field, "%.10g", v);
          break;
        case F::kInt:
          std::snprintf(field, sizeof field, "%d", static_cast<int>(v));
          break;
      }
      if (c) csv += ',';
      csv += field;
    }
    csv += '\n';
  }
  return csv;
}

std::string timingCsv(const RunResult& r) {
  const std::string& e = r.estimator_name;
  const std::string& c = r.controller_name;
  std::string out = "t_s," + e + "_estimation_us," + e + "_preparation_us," + c + "_feedback_us," +
                    c + "_preparation_us\n";
  char line[256];
  for (const SampleRecord& s : r.recorder.samples()) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f,%.3f\n", s.t_s,
                  s.times.estimator_estimation_us, s.times.estimator_preparation_us,
                  s.times.controller_feedback_us, s.times.controller_preparation_us);
    out += line;
  }
  return out;
}

Json summaryJson(const Scenario& sc, const RunResult& r) {
  const RunMetrics& m = r.metrics;
  Json j;
  j["schema_version"] = 1;
  j["fieldtrack_version"] = versionString();
  j["scenario"] = sc.toJson();
  j["seed"] = sc.getInt("seed");
  j["stack"] = sc.getString("stack");
  j["plant"] = sc.getString("plant");
  j["estimator"] = r.estimator_name;
  j["controller"] = r.controller_name;
  j["duration_s"] = r.duration_s;
  j["realtime_factor"] = r.realtime_factor;
  j["samples"] = r.recorder.samples().size();
  j["tracking"] = trackingJson(sc, m);
  j["estimation"] = {{"beta_rmse_rad", number(m.beta_rmse_rad)},
                     {"kappa_rmse", number(m.kappa_rmse)},
                     {"kappa_mae_strips", number(m.kappa_mae_strips)},
                     {"kappa_mae_strips_window", number(m.kappa_mae_strips_window)},
                     {"mu_rmse_turns", number(m.mu_rmse_turns)},
                     {"param_bound_violations", m.param_bound_violations},
                     {"param_max_excess", m.param_max_excess}};
  j["truth"] = {{"kappa_mean", number(m.truth_kappa_mean)},
                {"mu_mean_turns", number(m.truth_mu_mean_turns)}};
  j["constraints"] = {{"steering_angle_violations", m.steering_angle_violations},
                      {"plan_steering_angle_violations", m.plan_steer_angle_violations},
                      {"plan_steering_rate_violations", m.plan_steer_rate_violations}};
  j["timing_us"] = timingJson(r);
  j["solver"] = {{"qp_failures", m.qp_failures}, {"safe_stop", m.safe_stop}};
  j["health"] = healthJson(r.health);
  j["notes"] = m.notes;
  Json plugins = Json::array();
  for (const LoadedPlugin& p : loadedPlugins()) {
    plugins.push_back(
        {{"path", p.path}, {"built_against", p.built_against}, {"components", p.components}});
  }
  j["plugins"] = plugins;
  return j;
}

std::string scenarioYaml(const Scenario& sc) {
  std::string header = versionString() + "\nterrain generator " + Terrain::generatorVersion();
  for (const LoadedPlugin& p : loadedPlugins()) {
    header += "\nplug-in " + p.path + " (replay with --plugin " + p.path + ")";
  }
  return sc.toYaml(header);
}

std::string measurementsCsv(const Recorder& recorder) {
  const std::vector<SampleRecord>& samples = recorder.samples();
  const bool with_imu = std::any_of(samples.begin(), samples.end(),
                                    [](const SampleRecord& s) { return s.y.imu_valid; });
  std::string csv = measurementLogHeader(with_imu);
  for (const SampleRecord& s : samples) csv += measurementLogRow(s.y, s.command, with_imu);
  return csv;
}

void checkRunDirectoryWritable(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw ScenarioError(option, "", "expected a directory, found ''");
  fs::path p = fs::absolute(fs::path(dir));
  std::error_code ec;
  if (fs::exists(p, ec) && !fs::is_directory(p, ec)) {
    throw ScenarioError(option, "", dir + " exists and is not a directory");
  }
  while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  if (!fs::is_directory(p, ec)) {
    throw ScenarioError(option, "",
                        "cannot create " + dir + ": " + p.string() + " is not a directory");
  }
  if (::access(p.c_str(), W_OK | X_OK) != 0) {
    throw ScenarioError(option, "",
                        "cannot write " + dir + ": " + p.string() + ": " + std::strerror(errno));
  }
}

void writeRunDirectory(const std::string& dir, const Scenario& sc, const RunResult& r,
                       const RunDirectoryOptions& options) {
  const fs::path d(dir);
  fs::create_directories(d);
  // Every file is on disk before any is replaced: a full disk leaves the previous run as it was.
  PendingFile samples((d / "samples.csv").string(), samplesCsv(r));
  PendingFile timing((d / "timing.csv").string(), timingCsv(r));
  PendingFile scenario((d / "scenario.yaml").string(), scenarioYaml(sc));
  std::optional<PendingFile> measurements;
  if (options.log_measurements) {
    measurements.emplace((d / "measurements.csv").string(), measurementsCsv(r.recorder));
  }
  PendingFile summary((d / "summary.json").string(), summaryJson(sc, r).dump(2) + "\n");
  fs::remove(d / "summary.json");
  fs::remove_all(d / "figures");
  fs::remove(d / "video.mp4");
  // A log left by an earlier run into DIR would not be this run's.
  if (!measurements) fs::remove(d / "measurements.csv");
  samples.commit();
  timing.commit();
  scenario.commit();
  if (measurements) measurements->commit();
  summary.commit();
}

}  // namespace ft
