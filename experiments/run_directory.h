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
/// it, in the measurement-log format (engine/measurement_log.h), every number exact; with the
/// IMU's columns when the plant carries an IMU (a sample of the run has imu_valid: the Bullet
/// tractor's every sample has).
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

/// Checks, writing nothing, that a run directory can be written at `dir`: `dir` is a writable
/// directory, or does not exist and its nearest existing ancestor is one. Called before a
/// simulation, so that a bad --out costs nothing.
/// @throws ScenarioError naming `option` (e.g. "--out") and what is wrong.
void checkRunDirectoryWritable(const std::string& dir, const std::string& option);

/// Writes the run directory. summary.json is written last, by rename, so its presence marks a
/// complete run. What an earlier run left there and this one replaces is removed first: its
/// summary.json, figures/ and video.mp4 (stdout.txt and stderr.txt, a batch's, stay).
void writeRunDirectory(const std::string& dir, const Scenario& sc, const RunResult& r,
                       const RunDirectoryOptions& options = RunDirectoryOptions{});

}  // namespace ft
