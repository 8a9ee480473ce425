#pragma once
// The run directory of one run (docs/outputs.md): summary.json, samples.csv (deterministic),
// timing.csv (wall-clock, never deterministic), and the resolved scenario.yaml that replays it.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "experiments/run.h"
#include "experiments/scenario.h"

namespace ft {

/// One column of samples.csv: its name, unit and meaning, from one table (sampleColumns()) that
/// writes the header, every row, and is the schema docs/outputs.md publishes.
struct SampleColumn {
  enum class Format {
    kTime,     ///< %.3f
    kSegment,  ///< approach, strip or headland
    kReal,     ///< %.10g
    kInt,      ///< %d
  };
  const char* name;
  const char* unit;  ///< "" for dimensionless values, counts and labels
  const char* meaning;
  Format format;
  /// The value of a sample (kSegment: the Segment as a number).
  double (*value)(const SampleRecord& s, const SampleDerived& d);
  /// Known only in a closed loop: the plant's truth, what is derived from it, and the
  /// controller's health. A replay of a measurement log writes nan there.
  bool closed_loop_only = false;
};

/// The columns of samples.csv, in order.
const std::vector<SampleColumn>& sampleColumns();

/// Where the records of samples.csv come from.
enum class SampleSource {
  kClosedLoop,  ///< a run: every column
  kReplay,      ///< a replay of a measurement log: the closed-loop-only columns are nan
};

/// samples.csv of a run: the header, then one line per sample.
std::string samplesCsv(const RunResult& r, SampleSource source = SampleSource::kClosedLoop);

/// scenario.yaml of a run: the resolved scenario under its header comments (the version, the
/// terrain generator, the plug-ins loaded).
std::string scenarioYaml(const Scenario& sc);

/// measurements.csv: what the estimator was handed at each sample and the command issued after
/// it, in the measurement-log format (engine/measurement_log.h), every number exact.
std::string measurementsCsv(const Recorder& recorder);

struct RunDirectoryOptions {
  bool log_measurements = false;  ///< also write measurements.csv
};

/// timing.csv of a run: the wall-clock phase times of every sample [us].
std::string timingCsv(const RunResult& r);

/// summary.json of a run. The phase timings are named after the registered components
/// (`<estimator>_estimation`, `<estimator>_preparation`, `<controller>_feedback`,
/// `<controller>_preparation`), for components with phases.
nlohmann::ordered_json summaryJson(const Scenario& sc, const RunResult& r);

/// Writes the run directory. summary.json is written last, by rename, so its presence marks a
/// complete run.
void writeRunDirectory(const std::string& dir, const Scenario& sc, const RunResult& r,
                       const RunDirectoryOptions& options = RunDirectoryOptions{});

}  // namespace ft
