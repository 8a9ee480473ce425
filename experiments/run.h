#pragma once
// One closed-loop run from a resolved scenario: the components from the registries
// (components.h), the lockstep loop, and the metrics. Writing the run directory is
// run_directory.h.

#include <functional>
#include <string>

#include "controller/loop_supervisor.h"
#include "engine/recorder.h"
#include "engine/simulator.h"
#include "experiments/components.h"
#include "experiments/health.h"
#include "experiments/metrics.h"
#include "experiments/scenario.h"

namespace ft {

MetricsOptions metricsOptionsFrom(const ScenarioReader& sc);
HealthOptions healthOptionsFrom(const ScenarioReader& sc);
LoopSupervisorOptions supervisorOptionsFrom(const ScenarioReader& sc);

struct RunResult {
  Recorder recorder;
  RunMetrics metrics;
  RunHealth health;
  double duration_s = 0.0;  ///< simulated
  double wall_s = 0.0;      ///< wall time of the closed loop, set-up excluded
  double realtime_factor = 0.0;
  std::string estimator_name, controller_name;  ///< as registered
  bool estimator_has_phases = false, controller_has_phases = false;
};

/// Called just before and just after the closed loop itself (set-up and metrics excluded), e.g.
/// by the test that counts the loop's heap allocations. Either may be empty.
struct LoopHooks {
  std::function<void()> before_loop;
  std::function<void()> after_loop;
};

/// One closed loop built from a resolved scenario: its components, the record and the simulator,
/// run whole (runScenario) or driven one sample at a time through simulator() (the Python
/// module's Simulation). Not movable: the simulator refers to the components and the record.
class ClosedLoop {
 public:
  /// Builds plant, estimator and controller through the registries. A scenario whose periods do
  /// not fit together is a ScenarioError.
  explicit ClosedLoop(const Scenario& sc);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  Simulator& simulator() { return simulator_; }
  const LoopComponents& components() const { return components_; }
  /// The result of the samples recorded so far (all of them once the simulator has finished):
  /// the record, the metrics and the names; `wall_s` is the loop's wall time. Moves the record
  /// out, so call it once.
  RunResult finish(double wall_s);

 private:
  const Scenario scenario_;  // a copy: the Python module's Simulation outlives its caller's
  LoopComponents components_;
  SimulatorOptions options_;
  RunResult result_;
  LoopSupervisor supervisor_;
  Simulator simulator_;
};

/// Builds plant, estimator and controller from the scenario and runs the closed loop.
RunResult runScenario(const Scenario& sc, const LoopHooks& hooks = LoopHooks{});

/// The fieldtrack version with its commit, as recorded in every output.
std::string versionString();

}  // namespace ft
