#include "experiments/run.h"

#include "fieldtrack/version.h"

namespace ft {

std::string versionString() {
  return std::string("fieldtrack ") + kVersion + " (" + kGitCommit + ", " + kBuildFlavour + ")";
}

MetricsOptions metricsOptionsFrom(const ScenarioReader& sc) {
  MetricsOptions o;
  o.scoring_start_s = sc.getDouble("scoring.start_s");
  o.param_min = sc.getDouble("mhe.param_min");
  o.param_max = sc.getDouble("mhe.param_max");
  o.kappa_window_s =
      static_cast<double>(sc.getInt("mhe.horizon")) * sc.getDouble("sample.period_s");
  o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
  o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
  return o;
}

namespace {

SimulatorOptions simulatorOptionsFrom(const Scenario& sc, const Reference& reference) {
  SimulatorOptions so;
  so.physics_rate_hz = sc.getDouble("physics.rate_hz");
  so.actuation_period_s = sc.getDouble("actuation.period_s");
  so.sample_period_s = sc.getDouble("sample.period_s");
  const double duration = sc.getDouble("duration_s");
  so.duration_s = duration > 0.0 ? duration : reference.duration_s();
  so.latency =
      sc.getString("latency.mode") == "measured" ? LatencyMode::kMeasured : LatencyMode::kNextTick;
  return so;
}

Simulator makeSimulator(const Scenario& sc, const SimulatorOptions& so,
                        const LoopComponents& c, Recorder& recorder) {
  try {
    return Simulator(so, *c.plant, *c.estimator, *c.controller, recorder);
  } catch (const SimulatorError& e) {
    // The periods fit or not together; no one key is at fault.
    throw ScenarioError("scenario", "",
                        "physics.rate_hz " + sc.text("physics.rate_hz") + ", actuation.period_s " +
                            sc.text("actuation.period_s") + " and sample.period_s " +
                            sc.text("sample.period_s") + " do not fit: " + e.what());
  }
}

}  // namespace

ClosedLoop::ClosedLoop(const Scenario& sc)
    : scenario_(sc),
      components_(sc),
      options_(simulatorOptionsFrom(sc, components_.reference)),
      simulator_(makeSimulator(sc, options_, components_, result_.recorder)) {}

RunResult ClosedLoop::finish(double wall_s) {
  RunResult r = std::move(result_);
  r.wall_s = wall_s;
  r.duration_s = options_.duration_s;
  r.realtime_factor = r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0;
  r.metrics = computeMetrics(r.recorder.samples(), components_.reference,
                             metricsOptionsFrom(scenario_));
  r.estimator_name = components_.estimator_name;
  r.controller_name = components_.controller_name;
  r.estimator_has_phases = components_.estimator->hasPhases();
  r.controller_has_phases = components_.controller->hasPhases();
  return r;
}

RunResult runScenario(const Scenario& sc, const LoopHooks& hooks) {
  ClosedLoop loop(sc);
  if (hooks.before_loop) hooks.before_loop();
  const double wall_s = loop.simulator().run();
  if (hooks.after_loop) hooks.after_loop();
  return loop.finish(wall_s);
}

}  // namespace ft
