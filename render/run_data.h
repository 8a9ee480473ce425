#pragma once
// What the figures need from a run directory (docs/design.md, section 10): samples.csv, timing.csv
// when present, and summary.json (the phase timings, the scenario's bounds, the version). A run
// directory without summary.json is incomplete and refused.

#include <optional>
#include <string>
#include <vector>

#include "render/csv_table.h"

namespace ft {

/// One solver phase's timing statistics from summary.json's timing_us, in microseconds.
struct PhaseTiming {
  std::string name;  ///< mhe_preparation, mhe_estimation, nmpc_preparation or nmpc_feedback
  double mean_us = 0.0, p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
};

/// A recorded run, read back.
struct RunData {
  std::string dir;
  CsvTable samples;
  std::optional<CsvTable> timing;     ///< timing.csv, absent in older run directories
  std::vector<PhaseTiming> phases;    ///< the phases summary.json records, in its order
  double steer_angle_max_rad = 0.0;   ///< scenario nmpc.steer_angle_max_deg, else 35°
  double steer_rate_max_radps = 0.0;  ///< scenario nmpc.steer_rate_max_degps, else 35°/s
  double scoring_start_s = 0.0;       ///< tracking.scoring_start_s; NaN when not recorded
  std::string version, estimator, controller, plant;
  long long seed = 0;
};

/// Reads run_dir. Throws CsvError for a malformed CSV file and std::runtime_error naming the file
/// and the field for a missing or malformed summary.json.
RunData loadRunData(const std::string& run_dir);

}  // namespace ft
