#include "experiments/run.h"

#include "controller/loop_supervisor.h"
#include <cmath>
#include <cstdio>
#include <optional>

#include "engine/simulator.h"
#include "experiments/components.h"
#include "experiments/fault_profile.h"

#include <cmath>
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

HealthOptions healthOptionsFrom(const ScenarioReader& sc) {
  HealthOptions o;
  o.scoring_start_s = sc.getDouble("scoring.start_s");
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
  o.bound_tolerance_mps = sc.getDouble("health.bound_tolerance_mps");
  o.speed_margin_mps = sc.getDouble("health.speed_margin_mps");
  o.hold_s = sc.getDouble("health.hold_s");
  o.recovery_error_m = sc.getDouble("health.recovery_error_m");
  o.recovery_window_s = sc.getDouble("health.recovery_window_s");
  for (const FaultWindow& w : faultWindows(sc)) {
    if (!std::isfinite(w.end_s)) {
      o.persistent_fault = true;
    } else if (!(w.end_s <= o.fault_end_s)) {  // NaN at first
      o.fault_end_s = w.end_s;
    }
  }
  return o;
}

LoopSupervisorOptions supervisorOptionsFrom(const ScenarioReader& sc) {
  LoopSupervisorOptions o;
  o.gps_lost_s = sc.getDouble("safety.gps_lost_s");
  o.frozen_s = sc.getDouble("safety.frozen_s");
  o.stale_s = sc.getDouble("safety.stale_s");
  o.divergence_m = sc.getDouble("safety.divergence_m");
  o.arm_s = sc.getDouble("scoring.start_s");
  o.field_margin_m = sc.getDouble("safety.field_margin_m");
  o.stall_s = sc.getDouble("safety.stall_s");
  o.stall_distance_m = sc.getDouble("safety.stall_distance_m");
  o.stall_speed_mps = sc.getDouble("safety.stall_speed_mps");
  // A sensor can be seen to freeze only while its readings carry noise: all sensors' noise on
  // (sensors.noise), its own on (sensors.NAME.noise) and a sigma above zero. A noise-free
  // reading may hold one value for seconds, e.g. the wheel speed at its bound.
  const bool noise = sc.getBool("sensors.noise");
  const auto noisy = [&](const std::string& name, const char* sigma_key) {
    return noise && sc.getBool("sensors." + name + ".noise") &&
           sc.getDouble("sensors." + name + "." + sigma_key) > 0.0;
  };
  o.gps_noisy = noisy("gps", "sigma_m");
  o.delta_noisy = noisy("steer_angle", "sigma_rad");
  o.u1_noisy = noisy("wheel_speed", "sigma_mps");
  o.u2_noisy = noisy("steer_rate", "sigma_radps");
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
  const std::string mode = sc.getString("actuation.fault.mode");
  ActuatorFault& f = so.actuator_fault;
  f.mode = mode == "freeze"     ? ActuatorFault::Mode::kFreeze
           : mode == "saturate" ? ActuatorFault::Mode::kSaturate
                                : ActuatorFault::Mode::kNone;
  f.start_s = sc.getDouble("actuation.fault.start_s");
  f.duration_s = sc.getDouble("actuation.fault.duration_s");
  f.speed_max_mps = sc.getDouble("actuation.fault.speed_max_mps");
  f.steer_rate_max_radps = sc.getDouble("actuation.fault.steer_rate_max_radps");
  return so;
}

Simulator makeSimulator(const Scenario& sc, const SimulatorOptions& so, const LoopComponents& c,
                        Recorder& recorder, Supervisor* supervisor) {
  try {
    return Simulator(so, *c.plant, *c.estimator, *c.controller, recorder, supervisor);
  } catch (const SimulatorError& e) {
    // The periods fit or not together; no one key is at fault.
    throw ScenarioError("scenario", "",
                        "physics.rate_hz " + sc.text("physics.rate_hz") + ", actuation.period_s " +
                            sc.text("actuation.period_s") + " and sample.period_s " +
                            sc.text("sample.period_s") + " do not fit: " + e.what());
  }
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

ClosedLoop::ClosedLoop(const Scenario& sc)
    : scenario_(sc),
      components_(sc),
      options_(simulatorOptionsFrom(sc, components_.reference)),
      supervisor_(supervisorOptionsFrom(sc), components_.reference),
      simulator_(makeSimulator(sc, options_, components_, result_.recorder, &supervisor_)) {}

RunResult ClosedLoop::finish(double wall_s) {
  RunResult r = std::move(result_);
  r.wall_s = wall_s;
  r.duration_s = options_.duration_s;
  r.realtime_factor = r.wall_s > 0 ? r.duration_s / r.wall_s : 0.0;
  r.metrics = computeMetrics(r.recorder.samples(), components_.reference,
                             metricsOptionsFrom(scenario_));
  if (const auto note = tightTurnNote(scenario_, components_.reference)) {
    r.metrics.notes.push_back(*note);
  }
  r.health = computeHealth(r.recorder.samples(), r.metrics.derived, components_.reference,
                           healthOptionsFrom(scenario_));
  for (SafeStopEvent& e : r.health.safe_stops) {
    e.detail = e.reason == SafeStopReason::kQpFailures
                   ? "the controller's QP failed " + scenario_.text("nmpc.horizon") +
                         " times in a row"
                   : supervisor_.detail();
  }
  r.health.verdict = healthVerdict(r.health);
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
