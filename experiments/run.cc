#include "experiments/run.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "engine/simulator.h"
#include "experiments/components.h"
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
  if (duration <= 0.0 && !(reference.duration_s() <= kMaxRunDuration_s)) {
    throw ScenarioError(
        "scenario", "duration_s",
        "the reference lasts " + std::to_string(std::llround(reference.duration_s())) + " s (" +
            std::to_string(std::llround(reference.length_m())) + " m), beyond a run's cap of " +
            std::to_string(std::llround(kMaxRunDuration_s)) +
            " s; set duration_s to simulate its first part");
  }
  so.duration_s = duration > 0.0 ? duration : reference.duration_s();
  so.latency =
      sc.getString("latency.mode") == "measured" ? LatencyMode::kMeasured : LatencyMode::kNextTick;
  return so;
}

/// A note where the reference turns tighter than the tractor can at the controller's steering
/// bound (radius wheelbase / tan(delta_max)): such a stretch cannot be tracked, whatever the
/// controller does.
std::optional<std::string> tightTurnNote(const Scenario& sc, const Reference& reference) {
  const double min_radius_m =
      sc.getDouble("vehicle.wheelbase_m") / std::tan(sc.getRadians("nmpc.steer_angle_max_deg"));
  const std::optional<TightStretch> t = reference.firstStretchTighterThan(min_radius_m);
  if (!t) return std::nullopt;
  char text[320];
  std::snprintf(text, sizeof text,
                "reference: the path turns tighter than the tractor can, radius %.2f m at "
                "(%.2f, %.2f) m in s = %.1f-%.1f m, below the %.2f m of vehicle.wheelbase_m "
                "at nmpc.steer_angle_max_deg; the error there is the geometry's, not the "
                "controller's",
                t->radius_m, t->x_m, t->y_m, t->s_begin_m, t->s_end_m, min_radius_m);
  return std::string(text);
}

}  // namespace

RunResult runScenario(const Scenario& sc, const LoopHooks& hooks) {
  LoopComponents c(sc);
  const SimulatorOptions so = simulatorOptionsFrom(sc, c.reference);
  RunResult r;
  Simulator sim = [&]() {
    try {
      return Simulator(so, *c.plant, *c.estimator, *c.controller, r.recorder);
    } catch (const SimulatorError& e) {
      // The periods fit or not together; no one key is at fault.
      throw ScenarioError("scenario", "",
                          "physics.rate_hz " + sc.text("physics.rate_hz") +
                              ", actuation.period_s " + sc.text("actuation.period_s") +
                              " and sample.period_s " + sc.text("sample.period_s") +
                              " do not fit: " + e.what());
    }
  }();
  if (hooks.before_loop) hooks.before_loop();
  r.wall_s = sim.run();
  if (hooks.after_loop) hooks.after_loop();
  r.duration_s = so.duration_s;
  r.realtime_factor = r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0;
  r.metrics = computeMetrics(r.recorder.samples(), c.reference, metricsOptionsFrom(sc));
  if (const auto note = tightTurnNote(sc, c.reference)) r.metrics.notes.push_back(*note);
  r.estimator_name = c.estimator_name;
  r.controller_name = c.controller_name;
  r.estimator_has_phases = c.estimator->hasPhases();
  r.controller_has_phases = c.controller->hasPhases();
  return r;
}

}  // namespace ft
