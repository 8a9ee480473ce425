// The scenario's key table: the keys of the loop itself (below), then the keys every registered
// component declares beside its code (plants, estimators, controllers, references, soils), and
// the presets. Adding a loop key is one line below; a component's keys are added where the
// component is. Degrees only in keys whose names end in _deg (unit "deg") or _degps (unit
// "deg/s").

#include <algorithm>
#include <map>

#include "controller/controller_registry.h"
#include "controller/reference_registry.h"
#include "engine/simulator.h"
#include "estimator/estimator_registry.h"
#include "estimator/measurement_guard.h"
#include "experiments/scenario.h"
#include "terrain/soil.h"
#include "vehicle/plant_registry.h"

namespace ft {
namespace {

using namespace keys;

/// The keys of the loop and of what every component shares: the choices of components, timing,
/// the start, the vehicle's geometry, the actuator bounds and the sensors.
std::vector<KeySpec> loopKeys() {
  // clang-format off
  std::vector<KeySpec> k = {
    choice("stack", {"paper", "fieldtrack"}, "paper", "estimation and control stack: the paper's, or fieldtrack's beyond it; setting it applies the stack's layer of keys (`fieldtrack keys` lists them)"),
    choice("plant", plantRegistry().names(), "bullet", "simulated tractor (`fieldtrack components` describes each)"),
    choice("estimator", estimatorRegistry().names(), "mhe", "state and slip estimator (`fieldtrack components` describes each)"),
    choice("controller", controllerRegistry().names(), "nmpc", "path-tracking controller (`fieldtrack components` describes each)"),
    integer("seed", 1, atLeast(0), "run seed; every random stream (sensor noise, terrain) is derived from it"),
    real("duration_s", "s", 0.0, closed(0, kMaxRunDuration_s), "simulated time; 0 = the reference's duration"),
    choice("soil", soilRegistry().names(), "wet", "soil of the field: dry grass, wet grass (the paper's), mud, or the hard test surface"),

    real("physics.rate_hz", "Hz", 1000.0, closed(100, 10000), "rate of the physics ticks: terrain contact, tire-soil forces, rigid-body step"),
    real("actuation.period_s", "s", 0.005, aboveUpTo(0, 0.2), "period at which the latest command reaches the speed and steering actuators (the paper's 5 ms)"),
    real("sample.period_s", "s", 0.2, closed(0.01, 1), "sample period Ts of the sensors, the MHE and the NMPC"),
    choice("actuation.fault.mode", {"none", "freeze", "saturate"}, "none", "fault: the actuators hold the command in force at the window's start (freeze) or clip it to actuation.fault.*_max (saturate)"),
    real("actuation.fault.start_s", "s", -1.0, closed(-1, 3600), "fault: start of the actuator fault window; negative = never"),
    real("actuation.fault.duration_s", "s", 0.0, closed(0, 3600), "fault: length of the actuator fault window"),
    real("actuation.fault.speed_max_mps", "m/s", 0.5, closed(0, 10), "fault: wheel-speed command a saturated actuator reaches at most"),
    real("actuation.fault.steer_rate_max_radps", "rad/s", 0.1, closed(0, 10), "fault: steering rate a saturated actuator reaches at most"),
    choice("latency.mode", {"next_tick", "measured"}, "next_tick", "when a command takes effect: at the next actuation tick, or after the measured feedback time"),
    real("scoring.start_s", "s", 15.0, closed(0, 3600), "start of the scoring window of every metric; the approach before it is reported apart"),

    choice("reference.kind", referenceRegistry().names(), "pattern", "the reference to track: the paper's field pattern, or a CSV file (reference.file)"),
    real("reference.restart_s", "s", -1.0, closed(-1, 3600), "fault: the time-based reference restarts here, jumping back to its start to run the path again (a task source that starts the job over); negative = never"),

    real("start.lateral_offset_m", "m", 2.0, closed(-50, 50), "initial offset of the tractor from the reference's first point, positive to the left"),
    real("start.heading_error_deg", "deg", 20.0, closed(-180, 180), "initial heading error to the reference's direction, positive counter-clockwise"),

    real("vehicle.wheelbase_m", "m", 1.4, closed(0.5, 5), "wheelbase l of Eq. 1 (the paper's New Holland TZ25DA)"),
    flag("implement.raise_in_headlands", false, "the implement is lifted (no draft) while the reference is in a headland turn, as farmers do (on in stack=fieldtrack)"),
    real("speed_loop.gain", "-", 0.0, closed(0, 20), "wheel-speed loop compensation, every controller: command added per m/s by which the last interval's wheel speed missed the controller's; 0 = off (the paper's)"),
    real("speed_loop.integral_gain_1ps", "1/s", 0.0, closed(0, 20), "wheel-speed loop compensation: gain of the misses' integral"),
    real("speed_loop.max_mps", "m/s", 0.5, closed(0, 5), "wheel-speed loop compensation: bound of the correction"),

    real("nmpc.steer_rate_max_degps", "deg/s", 35.0, closed(1, 180), "bound on the steering rate |u2| (every controller)"),
    real("nmpc.steer_angle_max_deg", "deg", 35.0, closed(1, 89), "soft bound on the steering angle |δ| (every controller)"),
    real("nmpc.speed_max_mps", "m/s", 2.0, closed(0, 10), "upper bound on the wheel speed u1 (every controller): above it soft soil digs the wheels in rather than pulls"),
    integer("nmpc.integrator_steps", 1, closed(1, 100), "RK4 steps per sample interval (the NMPC's, the MHE's and the EKF's model)"),
    flag("nmpc.fixed_params", false, "every estimator and controller with κ = μ = 1 fixed: the no-adaptation ablation"),

    flag("sensors.noise", true, "false = noise-free sensors"),
    real("sensors.gps.sigma_m", "m", 0.03, closed(0, 10), "GPS error standard deviation on each axis (the paper's RTK fix)"),
    flag("sensors.gps.noise", true, "false = GPS fixes without position error (core, tails, multipath, float bias), dropouts as configured; the estimators still weigh the GPS by its sigma"),
    real("sensors.gps.antenna_offset_m", "m", 0.4, closed(0, 5), "distance d of the GPS antenna behind the rear axle (Eq. 6)"),
    real("sensors.gps.dropout_start_s", "s", -1.0, closed(-1, 3600), "start of a GPS dropout (fixes flagged invalid); negative = none"),
    real("sensors.gps.dropout_duration_s", "s", 0.0, closed(0, 3600), "length of the GPS dropout"),
    real("sensors.gps.float_start_s", "s", -1.0, closed(-1, 3600), "fault: start of a scheduled RTK float episode (fixes biased by sensors.gps.float_bias_*); negative = none"),
    real("sensors.gps.float_episode_s", "s", 0.0, closed(0, 3600), "fault: length of the scheduled float episode"),
    real("sensors.gps.float_bias_x_m", "m", 0.0, closed(-100, 100), "fault: bias of the scheduled float episode, east"),
    real("sensors.gps.float_bias_y_m", "m", 0.0, closed(-100, 100), "fault: bias of the scheduled float episode, north"),
    real("sensors.gps.jump_start_s", "s", -1.0, closed(-1, 3600), "fault: start of a multipath jump (fixes offset by sensors.gps.jump_*_m); negative = none"),
    real("sensors.gps.jump_duration_s", "s", 0.0, closed(0, 3600), "fault: length of the multipath jump"),
    real("sensors.gps.jump_x_m", "m", 0.0, closed(-100, 100), "fault: offset of the multipath jump, east"),
    real("sensors.gps.jump_y_m", "m", 0.0, closed(-100, 100), "fault: offset of the multipath jump, north"),
    real("sensors.gps.stale_start_s", "s", -1.0, closed(-1, 3600), "fault: the receiver repeats its last fix and time stamp from here; negative = never"),
    real("sensors.gps.stale_duration_s", "s", 0.0, closed(0, 3600), "fault: how long the receiver stays stale"),
    real("sensors.gps.nonfinite_start_s", "s", -1.0, closed(-1, 3600), "fault: the receiver reports valid fixes with a NaN position from here; negative = never"),
    real("sensors.gps.nonfinite_duration_s", "s", 0.0, closed(0, 3600), "fault: how long the fixes stay NaN"),
    real("sensors.gps.antenna_height_m", "m", 2.0, closed(0.1, 5), "Bullet tractor: height of the GPS antenna on the roll bar (roll and pitch move it)"),
    real("sensors.gps.tail_probability", "", 0.02, closed(0, 1), "Bullet tractor: share of GPS fixes from the heavy-tailed component"),
    real("sensors.gps.tail_scale", "", 4.0, closed(1, 100), "Bullet tractor: sigma of the heavy tail over the core sigma"),
    real("sensors.gps.multipath_sigma_m", "m", 0.01, closed(0, 1), "Bullet tractor: stationary sigma of the slow multipath drift"),
    real("sensors.gps.multipath_tau_s", "s", 20.0, closed(0.1, 3600), "Bullet tractor: correlation time of the multipath drift"),
    real("sensors.gps.float_rate_per_s", "1/s", 1.0 / 600.0, closed(0, 1), "Bullet tractor: rate of float-solution episodes"),
    real("sensors.gps.float_duration_s", "s", 8.0, closed(0, 600), "Bullet tractor: mean length of a float-solution episode"),
    real("sensors.gps.float_sigma_m", "m", 0.15, closed(0, 10), "Bullet tractor: per-episode bias sigma of a float solution"),
    real("sensors.gps.dropout_rate_per_s", "1/s", 1.0 / 120.0, closed(0, 1), "Bullet tractor: rate of random GPS dropouts (fixes flagged invalid)"),
    real("sensors.gps.dropout_mean_s", "s", 1.0, closed(0, 600), "Bullet tractor: mean length of a random dropout"),
    real("sensors.steer_angle.sigma_rad", "rad", 0.01745, closed(0, 1), "steering-angle potentiometer noise σ_δ"),
    flag("sensors.steer_angle.noise", true, "false = the steering potentiometer without noise; the estimators still weigh it by its sigma"),
    real("sensors.steer_angle.bias_rad", "rad", 0.0, closed(-0.5, 0.5), "fault: calibration offset of the steering potentiometer, added to its reading"),
    real("sensors.steer_angle.scale", "", 1.0, closed(0, 10), "fault: gain error of the steering potentiometer (reading = scale · δ + bias + noise)"),
  };
  // clang-format on
  append(k, sensorFaultWindows("sensors.steer_angle", "the potentiometer",
                               "the potentiometer's reading freezes",
                               "its last reading and time stamp held"));
  // clang-format off
  append(k, {
    real("sensors.wheel_speed.sigma_mps", "m/s", 0.1, closed(0, 5), "wheel-speed sensor noise σ_u1"),
    flag("sensors.wheel_speed.noise", true, "false = the wheel-speed sensor without noise; the estimators still weigh it by its sigma"),
    real("sensors.wheel_speed.bias_mps", "m/s", 0.0, closed(-5, 5), "fault: offset of the wheel-speed sensor, added to its reading"),
    real("sensors.wheel_speed.scale", "", 1.0, closed(0, 10), "fault: gain error of the wheel-speed sensor, e.g. a wrong rolling radius"),
  });
  // clang-format on
  append(k, sensorFaultWindows("sensors.wheel_speed", "the wheel-speed sensor",
                               "the wheel-speed reading freezes",
                               "its last reading and time stamp held"));
  // clang-format off
  append(k, {
    real("sensors.steer_rate.sigma_radps", "rad/s", 0.1, closed(0, 5), "steering-rate sensor noise σ_u2"),
    flag("sensors.steer_rate.noise", true, "false = the steering-rate sensor without noise; the estimators still weigh it by its sigma"),
    real("sensors.steer_rate.bias_radps", "rad/s", 0.0, closed(-1, 1), "fault: offset of the steering-rate sensor, added to its reading"),
    real("sensors.steer_rate.scale", "", 1.0, closed(0, 10), "fault: gain error of the steering-rate sensor"),
  });
  // clang-format on
  append(k, sensorFaultWindows("sensors.steer_rate", "the steering-rate sensor",
                               "the steering-rate reading freezes",
                               "its last reading and time stamp held"));
  // clang-format off
  append(k, {

    real("health.bound_tolerance_mps", "m/s", 0.02, closed(0, 1), "health: a wheel-speed command this close to nmpc.speed_max_mps counts as at the bound"),
    real("health.speed_margin_mps", "m/s", 0.1, closed(0, 10), "health: a sample is traction-limited when the command is at the bound and the true ground speed is below the reference speed by more than this"),
    real("health.recovery_error_m", "m", 0.5, closed(0, 100), "health: after the last fault window the run has recovered once the true time-based error is below this"),
    real("health.recovery_window_s", "s", 10.0, closed(0, 3600), "health: a recovery counts when it comes within this long of the fault window's end"),
    real("health.hold_s", "s", 3.0, closed(0, 3600), "health: a traction-limited stretch this long means the reference speed was not held"),

    real("safety.gps_lost_s", "s", 10.0, closed(0, 3600), "safe stop when no valid GPS fix came for this long; 0 = never"),
    real("safety.frozen_s", "s", 3.0, closed(0, 3600), "safe stop when a noisy sensor's reading has not changed for this long (a frozen sensor); 0 = never"),
    real("safety.stale_s", "s", 1.0, closed(0, 3600), "safe stop when a sensor's time stamp has not advanced for this long; 0 = never"),
    real("safety.divergence_m", "m", 10.0, closed(0, 1e4), "safe stop when the estimated position is this far from the time-based reference, once it has been closer or the scoring window began; 0 = never"),
    real("safety.field_margin_m", "m", 20.0, closed(0, 1e4), "safe stop when the estimated position leaves the reference's bounding box grown by this margin; 0 = never"),
    real("safety.stall_s", "s", 10.0, closed(0, 3600), "safe stop when, commanded above safety.stall_speed_mps throughout this long, the GPS antenna moved less than safety.stall_distance_m; 0 = never"),
    real("safety.stall_distance_m", "m", 0.3, closed(0, 100), "distance below which a commanded tractor counts as not moving"),
    real("safety.stall_speed_mps", "m/s", 0.3, closed(0, 10), "wheel-speed command above which the tractor counts as commanded to move"),
  });
  // clang-format on
  return k;
}

bool sameSpec(const KeySpec& a, const KeySpec& b) {
  return a.name == b.name && a.type == b.type && a.unit == b.unit &&
         a.default_value == b.default_value && a.min == b.min && a.max == b.max &&
         a.min_open == b.min_open && a.max_open == b.max_open && a.choices == b.choices &&
         a.doc == b.doc;
}

/// Appends a component's keys; a key declared twice must be declared the same way.
void collect(std::vector<KeySpec>& out, std::map<std::string, std::string>& owner,
             const std::string& who, const std::vector<KeySpec>& keys) {
  for (const KeySpec& k : keys) {
    const auto it =
        std::find_if(out.begin(), out.end(), [&](const KeySpec& o) { return o.name == k.name; });
    if (it == out.end()) {
      out.push_back(k);
      owner[k.name] = who;
    } else if (!sameSpec(*it, k)) {
      throw std::logic_error("scenario keys: '" + k.name + "' is declared by " + owner[k.name] +
                             " and differently by " + who);
    }
  }
}

template <class Registry>
void collectAll(std::vector<KeySpec>& out, std::map<std::string, std::string>& owner,
                const Registry& registry) {
  for (const auto& c : registry.entries()) {
    collect(out, owner, registry.kind() + " '" + c.name + "' (" + c.origin + ")", c.keys);
  }
}

/// The keys in sections: a section's keys follow one another, at every level, in the order the
/// section first appears, so the nested YAML writes each section once.
std::vector<KeySpec> grouped(std::vector<KeySpec> keys) {
  std::map<std::string, std::size_t> first;  // section or key -> order of first appearance
  std::vector<std::vector<std::size_t>> rank(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string& n = keys[i].name;
    for (std::size_t dot = n.find('.');; dot = n.find('.', dot + 1)) {
      const std::string prefix = dot == std::string::npos ? n : n.substr(0, dot);
      first.emplace(prefix, first.size());
      rank[i].push_back(first[prefix]);
      if (dot == std::string::npos) break;
    }
  }
  std::vector<std::size_t> order(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rank[a] < rank[b]; });
  std::vector<KeySpec> out;
  out.reserve(keys.size());
  for (std::size_t i : order) out.push_back(std::move(keys[i]));
  return out;
}

}  // namespace

std::vector<KeySpec> buildScenarioKeys() {
  std::vector<KeySpec> keys;
  std::map<std::string, std::string> owner;
  collect(keys, owner, "the loop", loopKeys());
  collect(keys, owner, "the measurement guard", gpsGateKeys());
  collectAll(keys, owner, plantRegistry());
  collectAll(keys, owner, estimatorRegistry());
  collectAll(keys, owner, controllerRegistry());
  collectAll(keys, owner, referenceRegistry());
  collectAll(keys, owner, soilRegistry());
  return grouped(std::move(keys));
}

namespace {

template <class Registry>
void listKind(std::string& out, const Registry& registry, const std::string& selected_by) {
  out += registry.kind() + "s (" + selected_by + "):\n";
  for (const auto& c : registry.entries()) {
    out += "  " + c.name + std::string(c.name.size() < 14 ? 14 - c.name.size() : 1, ' ') +
           c.description + (c.origin == "built-in" ? "" : " [" + c.origin + "]") + "\n";
    if (c.keys.empty()) continue;
    std::string names;
    for (const KeySpec& k : c.keys) names += (names.empty() ? "" : ", ") + k.name;
    out += std::string(16, ' ') + "keys: " + names + "\n";
  }
}

}  // namespace

std::string componentsTable() {
  std::string out;
  listKind(out, plantRegistry(), "--set plant=NAME");
  listKind(out, estimatorRegistry(), "--set estimator=NAME");
  listKind(out, controllerRegistry(), "--set controller=NAME");
  listKind(out, referenceRegistry(), "--set reference.kind=NAME");
  listKind(out, soilRegistry(), "--set soil=NAME or terrain.patch_soil=NAME");
  return out;
}

const std::vector<Preset>& scenarioPresets() {
  static const std::vector<Preset> presets = {
      {"paper", "the paper's settings on wet, bumpy grass (the defaults)", {}},
      {"dry", "the paper's settings on dry grass", {{"soil", "dry"}}},
      {"mud",
       "the paper's settings in mud, with four-wheel drive (rear drive alone digs in)",
       {{"soil", "mud"}, {"vehicle.four_wheel_drive", "true"}}},
      {"hard", "the paper's settings on the hard test surface", {{"soil", "hard"}}},
      {"kinematic",
       "the paper's kinematic model as the plant, the MHE damped for an exact model",
       {{"plant", "kinematic"}, {"mhe.param_damping", "100"}}},
  };
  return presets;
}

namespace {

/// What stack=fieldtrack sets beyond the paper (docs/design.md, section 10; docs/results.md
/// measures each lever).
const std::vector<std::pair<std::string, std::string>>& fieldtrackLayer() {
  static const std::vector<std::pair<std::string, std::string>> layer = {
      {"terrain_compensation.enabled", "true"},
      {"gyro_heading.tau_s", "3"},
      {"speed_loop.gain", "2"},
      {"nmpc.weight_u1", "1.25"},
      {"nmpc.weight_u2", "1.25"},
      {"nmpc.lateral_weight_factor", "2"},
      {"implement.raise_in_headlands", "true"},
  };
  return layer;
}

}  // namespace

const std::vector<Preset>& scenarioStacks() {
  static const std::vector<Preset> stacks = [] {
    Preset paper{"paper", "the paper's model, weights, sensors and estimator (the defaults)", {}};
    for (const auto& [key, value] : fieldtrackLayer()) {
      const KeySpec* spec = findScenarioKey(key);
      if (!spec) throw std::logic_error("stack 'fieldtrack' sets unknown key '" + key + "'");
      paper.overrides.emplace_back(key, spec->default_value);
    }
    return std::vector<Preset>{
        paper,
        {"fieldtrack",
         "the paper's, with the IMU's terrain compensation of the GPS lever arm (docs/results.md "
         "measures each lever)",
         fieldtrackLayer()},
    };
  }();
  return stacks;
}

}  // namespace ft
