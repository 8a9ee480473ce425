#pragma once
// One closed-loop run from a resolved scenario, and its run directory (DESIGN.md section 8):
// summary.json, samples.csv (deterministic), timing.csv (wall-clock, never deterministic), and the
// resolved scenario.yaml that replays the run.

#include <functional>
#include <memory>
#include <string>

#include "controller/nmpc.h"
#include "controller/reference.h"
#include "engine/recorder.h"
#include "experiments/metrics.h"
#include "experiments/scenario.h"
#include "vehicle/kinematic_plant.h"

namespace ft {

/// Module options, each converted from the scenario in one place.
NmpcOptions nmpcOptionsFrom(const Scenario& sc);
KinematicPlantOptions kinematicPlantOptionsFrom(const Scenario& sc);
MetricsOptions metricsOptionsFrom(const Scenario& sc);
struct PathTrackerOptions;
struct MheOptions;
struct EkfOptions;
MheOptions mheOptionsFrom(const Scenario& sc);
EkfOptions ekfOptionsFrom(const Scenario& sc);
struct TerrainOptions;
struct TractorOptions;
TerrainOptions terrainOptionsFrom(const Scenario& sc, const Reference& reference);
TractorOptions tractorOptionsFrom(const Scenario& sc);
PathTrackerOptions pathTrackerOptionsFrom(const Scenario& sc);
/// The paper pattern, or the CSV file of `reference.file`. Throws ScenarioError naming the key.
Reference referenceFrom(const Scenario& sc);

struct RunResult {
  Recorder recorder;
  RunMetrics metrics;
  double duration_s = 0.0;  ///< simulated
  double wall_s = 0.0;      ///< wall time of the closed loop, set-up excluded
  double realtime_factor = 0.0;
  std::string estimator_name, controller_name;
  bool estimator_has_phases = false, controller_has_phases = false;
};

/// Called just before and just after the closed loop itself (set-up and metrics excluded), e.g.
/// by the test that counts the loop's heap allocations. Either may be empty.
struct LoopHooks {
  std::function<void()> before_loop;
  std::function<void()> after_loop;
};

/// Builds plant, estimator and controller from the scenario and runs the closed loop.
RunResult runScenario(const Scenario& sc, const LoopHooks& hooks = LoopHooks{});

/// summary.json of a run, as the contract of DESIGN.md section 8 lays it out.
nlohmann::ordered_json summaryJson(const Scenario& sc, const RunResult& r);

/// Writes the run directory. summary.json is written last, by rename, so its presence marks a
/// complete run.
void writeRunDirectory(const std::string& dir, const Scenario& sc, const RunResult& r);

/// The fieldtrack version with its commit, as recorded in every output.
std::string versionString();

}  // namespace ft
