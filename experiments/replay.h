#pragma once
// Replay of a measurement log (engine/measurement_log.h) through an estimator (docs/design.md,
// "Replay"): the estimator the scenario selects, built by the same registry with the same
// options as in a closed loop, is handed the log's samples in the loop's order — estimation
// phase, then the preparation phase with the command issued after the sample — inside the
// measurement guard the loop wraps it in (estimator/measurement_guard.h), so a run's own
// measurements.csv and scenario.yaml give that run's estimates bit for bit.
//
// Time: the MHE and the EKF are discretized at sample.period_s (Ts); their RK4 map and the MHE's
// window assume every interval is Ts. A log's rows must therefore lie on the grid t_0 + n Ts
// (t_0 the first row's time stamp) within kGridTolerance Ts, one row per grid slot. A slot with no
// row (a gap) becomes a sample whose fix and IMU sample are invalid and whose steering angle,
// wheel speed, steering rate and command hold the previous row's values; a gap longer than
// ReplayOptions::max_gap_s is refused. A row off the grid, or a second row in a slot, is refused
// naming its line.

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "engine/measurement_log.h"
#include "experiments/run.h"
#include "experiments/scenario.h"

namespace ft {

/// A log that does not fit the estimator (off its sample grid, a gap too long, an estimator that
/// needs the ground truth); what() names the file and line.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest distance of a row's time stamp from its grid slot, as a fraction of Ts [-].
inline constexpr double kGridTolerance = 0.05;

struct ReplayOptions {
  double max_gap_s = 1.0;  ///< longest stretch of missing rows that is filled [s]
};

/// A stretch of missing rows, filled as described above.
struct ReplayGap {
  std::size_t after_line = 0;  ///< the last row before it
  double from_s = 0.0;         ///< time of its first filled sample [s]
  int samples = 0;             ///< filled samples
};

struct ReplayResult {
  /// samples: the records of samples.csv; recorder samples' truth is NaN, controller health
  /// default (written as nan), times the estimator's phases. metrics.derived: the reference
  /// columns and the estimated error; the truth's are NaN.
  RunResult run;
  std::size_t log_rows = 0;
  int filled_samples = 0;
  int invalid_fixes = 0;  ///< samples handed over with an invalid fix, filled ones included
  std::vector<ReplayGap> gaps;
  int estimator_qp_failures = 0;  ///< samples after start-up whose est_qp_status is not 0
};

/// Runs the scenario's estimator over the log. Checks the whole log against the grid before the
/// estimator runs.
/// @throws ReplayError as above; ScenarioError or PluginError from building the estimator.
ReplayResult replayLog(const MeasurementLog& log, const Scenario& sc,
                       const ReplayOptions& options = ReplayOptions{});

/// summary.json of a replay (docs/outputs.md, "Replay directory").
/// @param scenario_file the scenario file given, empty for none
nlohmann::ordered_json replaySummaryJson(const Scenario& sc, const ReplayResult& r,
                                         const MeasurementLog& log, const std::string& log_path,
                                         const std::string& scenario_file);

/// Writes the replay directory: samples.csv, scenario.yaml, then summary.json, each by rename.
void writeReplayDirectory(const std::string& dir, const Scenario& sc, const ReplayResult& r,
                          const MeasurementLog& log, const std::string& log_path,
                          const std::string& scenario_file);

}  // namespace ft
