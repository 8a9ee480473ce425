#include "experiments/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "controller/reference_registry.h"
#include "engine/file_io.h"
#include "engine/scenario_key.h"
#include "estimator/estimator_registry.h"
#include "estimator/measurement_guard.h"
#include "experiments/run_directory.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A log has no ground truth: an estimator that asks for it cannot be replayed.
class NoTruth final : public TruthSource {
 public:
  explicit NoTruth(std::string estimator) : estimator_(std::move(estimator)) {}
  Truth truth() const override {
    throw ReplayError("estimator '" + estimator_ +
                      "' reads the plant's ground truth, which a measurement log does not hold; "
                      "replay with --set estimator=mhe or ekf");
  }

 private:
  std::string estimator_;
};

Truth unknownTruth(double t_s) {
  Truth t;
  t.t_s = t_s;
  t.x.setConstant(kNaN);
  t.kappa = t.mu = t.u1_mps = t.u2_radps = kNaN;
  return t;
}

/// The samples the estimator is handed: the log's rows on the grid, gaps filled.
std::vector<LogSample> schedule(const MeasurementLog& log, double ts, const ReplayOptions& o,
                                ReplayResult& r) {
  std::vector<LogSample> out;
  if (log.samples.empty()) return out;
  const double t0 = log.samples.front().y.t_s;
  long last_slot = -1;
  for (const LogSample& s : log.samples) {
    const double slot_d = std::round((s.y.t_s - t0) / ts);
    const long slot = static_cast<long>(slot_d);
    const double off = s.y.t_s - (t0 + slot_d * ts);
    auto where = [&] {
      return log.source + ":" + std::to_string(s.line) + ": t_s " + formatDoubleExact(s.y.t_s) +
             " ";
    };
    if (std::abs(off) > kGridTolerance * ts) {
      throw ReplayError(where() + "is " + formatDoubleExact(off) +
                        " s off the estimator's sample grid t0 + n Ts (t0 " +
                        formatDoubleExact(t0) + " s, the first row's; Ts = sample.period_s " +
                        formatDoubleExact(ts) + " s; tolerance " +
                        formatDoubleExact(kGridTolerance * ts) +
                        " s); set sample.period_s to the logger's period");
    }
    if (slot == last_slot) {
      throw ReplayError(where() + "falls in the same sample slot as the row before it (Ts = " +
                        formatDoubleExact(ts) + " s): one row per sample period");
    }
    const long missing = slot - last_slot - 1;
    if (last_slot >= 0 && missing > 0) {
      if (static_cast<double>(missing) * ts > o.max_gap_s + 1e-9 * ts) {
        throw ReplayError(where() + "follows a gap of " + std::to_string(missing) +
                          " missing samples (" + formatDoubleExact(missing * ts) +
                          " s) after line " + std::to_string(out.back().line) +
                          ", longer than --max-gap " + formatDoubleExact(o.max_gap_s) + " s");
      }
      const LogSample held = out.back();
      r.gaps.push_back(
          {held.line, t0 + static_cast<double>(last_slot + 1) * ts, static_cast<int>(missing)});
      for (long k = last_slot + 1; k < slot; ++k) {
        LogSample f = held;
        f.y.t_s = t0 + static_cast<double>(k) * ts;
        f.y.gps_valid = false;
        f.y.imu_valid = false;  // no IMU sample either: its means are not held over the gap
        out.push_back(f);
      }
      r.filled_samples += static_cast<int>(missing);
    }
    out.push_back(s);
    last_slot = slot;
  }
  return out;
}

double microseconds(std::chrono::steady_clock::time_point a,
                    std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

/// The reference columns and the estimated error of a sample; the truth's are NaN.
SampleDerived deriveEstimated(const SampleRecord& s, const Reference& reference,
                              double scoring_start_s) {
  SampleDerived d;
  d.ref = reference.at(s.t_s);
  d.time_error_est_m = (s.estimate.x.head<2>() - Eigen::Vector2d(d.ref.x_m, d.ref.y_m)).norm();
  d.time_error_true_m = d.cross_track_true_m = d.along_track_true_m = d.lateral_true_m = kNaN;
  d.segment = s.t_s >= scoring_start_s - 1e-9 ? d.ref.segment : Segment::kApproach;
  return d;
}

/// What a replay can score: the estimated error; every metric of the truth is NaN (null).
RunMetrics replayMetrics(const std::vector<SampleRecord>& samples, const Reference& reference,
                         const MetricsOptions& o) {
  RunMetrics m;
  std::vector<double> all, strips, headlands;
  for (const SampleRecord& s : samples) {
    m.derived.push_back(deriveEstimated(s, reference, o.scoring_start_s));
    const SampleDerived& d = m.derived.back();
    if (d.segment == Segment::kApproach) continue;
    all.push_back(d.time_error_est_m);
    (d.segment == Segment::kStrip ? strips : headlands).push_back(d.time_error_est_m);
    const ParamVec& p = s.estimator.p_raw;
    const double excess = std::max({o.param_min - p.minCoeff(), p.maxCoeff() - o.param_max, 0.0});
    if (s.estimator.param_out_of_bounds) ++m.param_bound_violations;
    m.param_max_excess = std::max(m.param_max_excess, excess);
  }
  m.time_error_est = {errorStats(all), errorStats(strips), errorStats(headlands)};
  m.approach_duration_s = m.approach_max_m = kNaN;
  m.beta_rmse_rad = m.kappa_rmse = kNaN;
  m.notes.push_back(
      "replay of a measurement log: no ground truth, plant or controller, so every metric of "
      "the truth is null and only the estimated error is scored");
  return m;
}

}  // namespace

ReplayResult replayLog(const MeasurementLog& log, const Scenario& sc,
                       const ReplayOptions& options) {
  if (log.samples.empty()) {
    throw ReplayError(log.source + ": the measurement log has no rows after its header");
  }
  ReplayResult r;
  r.log_rows = log.samples.size();
  const double ts = sc.getDouble("sample.period_s");
  const std::vector<LogSample> samples = schedule(log, ts, options, r);

  const Reference reference = referenceFrom(sc);
  const KinematicModel model(sc.getDouble("vehicle.wheelbase_m"),
                             sc.getDouble("sensors.gps.antenna_offset_m"));
  const std::string name = sc.getString("estimator");
  const NoTruth no_truth(name);
  // Built as LoopComponents builds it (experiments/components.cc): the registry's estimator with
  // the scenario's options (terrain compensation included), inside the measurement guard.
  const std::unique_ptr<Estimator> estimator = std::make_unique<MeasurementGuard>(
      estimatorRegistry()
          .get(name, "estimator")
          .make(sc, EstimatorContext{model, no_truth, sc.getBool("nmpc.fixed_params")}),
      gpsGateOptionsFrom(sc));

  // The loop's order at a sample (engine/simulator.cc): estimation, the command, preparation.
  using Clock = std::chrono::steady_clock;
  Recorder& recorder = r.run.recorder;
  recorder.reserve(samples.size());
  const auto start = Clock::now();
  for (const LogSample& s : samples) {
    SampleRecord rec;
    rec.t_s = s.y.t_s;
    rec.y = s.y;
    rec.truth = unknownTruth(s.y.t_s);
    const auto t0 = Clock::now();
    rec.estimate = estimator->estimate(rec.y);
    const auto t1 = Clock::now();
    rec.command = s.command;
    estimator->prepare(rec.command);
    const auto t2 = Clock::now();
    rec.times.estimator_estimation_us = microseconds(t0, t1);
    rec.times.estimator_preparation_us = microseconds(t1, t2);
    rec.estimator = estimator->health();
    if (!rec.y.gps_valid) ++r.invalid_fixes;
    if (rec.estimate.valid && rec.estimator.qp_status != 0) ++r.estimator_qp_failures;
    recorder.add(rec);
  }
  r.run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  r.run.duration_s = samples.back().y.t_s - samples.front().y.t_s;
  r.run.realtime_factor = r.run.wall_s > 0 ? r.run.duration_s / r.run.wall_s : 0.0;
  r.run.metrics = replayMetrics(recorder.samples(), reference, metricsOptionsFrom(sc));
  r.run.estimator_name = name;
  r.run.estimator_has_phases = estimator->hasPhases();
  return r;
}

Json replaySummaryJson(const Scenario& sc, const ReplayResult& r, const MeasurementLog& log,
                       const std::string& log_path, const std::string& scenario_file) {
  // A run's schema, so the figures and a run reader read it; what a log cannot know is null.
  Json j = summaryJson(sc, r.run);
  j["plant"] = nullptr;
  j["controller"] = nullptr;
  for (const char* key : {"steering_angle_violations", "plan_steering_angle_violations",
                          "plan_steering_rate_violations"}) {
    j["constraints"][key] = nullptr;
  }
  j["solver"]["qp_failures"] = nullptr;
  j["solver"]["safe_stop"] = nullptr;
  j["solver"]["estimator_qp_failures"] = r.estimator_qp_failures;
  Json gaps = Json::array();
  for (const ReplayGap& g : r.gaps) {
    gaps.push_back({{"after_line", g.after_line}, {"from_s", g.from_s}, {"samples", g.samples}});
  }
  j["replay"] = {
      {"what",
       "the estimator of the scenario run over a measurement log at its time stamps; estimates "
       "and estimator health only"},
      {"log", log_path},
      {"scenario_file", scenario_file.empty() ? Json(nullptr) : Json(scenario_file)},
      {"log_rows", r.log_rows},
      {"filled_samples", r.filled_samples},
      {"invalid_fixes", r.invalid_fixes},
      {"gaps", gaps},
      {"has_command", log.has_command},
      {"has_imu", log.has_imu},
      {"ignored_columns", log.ignored_columns},
      {"sample_period_s", sc.getDouble("sample.period_s")},
      {"grid_tolerance_s", kGridTolerance * sc.getDouble("sample.period_s")},
  };
  return j;
}

void writeReplayDirectory(const std::string& dir, const Scenario& sc, const ReplayResult& r,
                          const MeasurementLog& log, const std::string& log_path,
                          const std::string& scenario_file) {
  const fs::path d(dir);
  fs::create_directories(d);
  fs::remove(d / "summary.json");
  // Files of an earlier run into DIR that a replay does not write would not describe it.
  for (const char* stale : {"timing.csv", "measurements.csv"}) fs::remove(d / stale);
  writeFileAtomically((d / "samples.csv").string(), samplesCsv(r.run, SampleSource::kReplay));
  writeFileAtomically((d / "scenario.yaml").string(), scenarioYaml(sc));
  writeFileAtomically((d / "summary.json").string(),
                      replaySummaryJson(sc, r, log, log_path, scenario_file).dump(2) + "\n");
}

}  // namespace ft
