// The registry of scenario keys and the presets: the one table where every key's name, type,
// unit, default, range and documentation live (DESIGN.md section 8). Adding a key is one line
// below; its consumer then reads it with Scenario::get*(). Degrees only in keys whose names end in
// _deg (unit "deg") or _degps (unit "deg/s").

#include "experiments/scenario.h"

#include <limits>

namespace ft {
namespace {

struct Range {
  double min, max;
  bool min_open = false, max_open = false;
};

/// [a, b]
Range closed(double a, double b) { return {a, b}; }
/// (a, b]
Range aboveUpTo(double a, double b) { return {a, b, true, false}; }
/// [a, +inf)
Range atLeast(double a) { return {a, std::numeric_limits<double>::infinity()}; }

KeySpec make(std::string name, KeyType type, std::string unit, std::string default_value, Range r,
             std::string doc) {
  return {
      std::move(name), type, std::move(unit), std::move(default_value), r.min, r.max, r.min_open,
      r.max_open,      {},   std::move(doc)};
}

KeySpec real(std::string name, std::string unit, double default_value, Range r, std::string doc) {
  return make(std::move(name), KeyType::kDouble, std::move(unit), formatDoubleExact(default_value),
              r, std::move(doc));
}

KeySpec integer(std::string name, long long default_value, Range r, std::string doc) {
  return make(std::move(name), KeyType::kInt, "", std::to_string(default_value), r, std::move(doc));
}

KeySpec flag(std::string name, bool default_value, std::string doc) {
  return make(std::move(name), KeyType::kBool, "", default_value ? "true" : "false", {0, 0},
              std::move(doc));
}

KeySpec path(std::string name, std::string doc) {
  return make(std::move(name), KeyType::kPath, "", "", {0, 0}, std::move(doc));
}

KeySpec choice(std::string name, std::vector<std::string> choices, std::string default_value,
               std::string doc) {
  KeySpec k =
      make(std::move(name), KeyType::kEnum, "", std::move(default_value), {0, 0}, std::move(doc));
  k.choices = std::move(choices);
  return k;
}

}  // namespace

const std::vector<KeySpec>& scenarioKeys() {
  // clang-format off
  static const std::vector<KeySpec> keys = {
    choice("plant", {"kinematic", "bullet"}, "bullet", "simulated tractor: the kinematic slip model of Eq. 1, or the Bullet tractor with tire-soil forces"),
    choice("estimator", {"truth", "mhe", "ekf"}, "mhe", "state and slip estimator: ground truth passed through, the MHE of Sec. 3, or the EKF baseline"),
    choice("controller", {"nmpc", "pure_pursuit", "stanley"}, "nmpc", "path-tracking controller: the NMPC of Sec. 4, or the pure-pursuit or Stanley baseline"),
    integer("seed", 1, atLeast(0), "run seed; every random stream (sensor noise, terrain) is derived from it"),
    real("duration_s", "s", 0.0, closed(0, 3600), "simulated time; 0 = the reference's duration"),
    choice("soil", {"dry", "wet", "mud", "hard"}, "wet", "soil of the field: dry grass, wet grass (the paper's), mud, or the hard test surface"),

    real("physics.rate_hz", "Hz", 1000.0, closed(100, 10000), "rate of the physics ticks: terrain contact, tire-soil forces, rigid-body step"),
    real("actuation.period_s", "s", 0.005, aboveUpTo(0, 0.2), "period at which the latest command reaches the speed and steering actuators (the paper's 5 ms)"),
    real("sample.period_s", "s", 0.2, closed(0.01, 1), "sample period Ts of the sensors, the MHE and the NMPC"),
    choice("latency.mode", {"next_tick", "measured"}, "next_tick", "when a command takes effect: at the next actuation tick, or after the measured feedback time"),
    real("scoring.start_s", "s", 15.0, closed(0, 3600), "start of the scoring window of every metric; the approach before it is reported apart"),

    path("reference.file", "CSV reference with columns x,y[,t] in m, m, s; empty = the paper's field pattern"),
    real("reference.speed_mps", "m/s", 1.5, aboveUpTo(0, 10), "speed along the reference: the time base of the pattern and of a file without a t column"),
    integer("reference.strips", 4, closed(1, 50), "number of strips of the field pattern"),
    real("reference.strip_length_m", "m", 45.0, closed(1, 1000), "length of each strip"),
    real("reference.strip_spacing_m", "m", 10.0, closed(1, 100), "distance between neighbouring strips"),
    real("reference.turn_radius_m", "m", 5.0, closed(2, 100), "radius of the headland U-turns"),
    real("reference.curve_amplitude_m", "m", 1.0, closed(0, 10), "amplitude of the gentle lateral sine along each strip"),
    real("reference.transition_length_m", "m", 3.0, closed(0, 50), "length of the curvature transitions into and out of each turn"),
    real("reference.strip_min_radius_m", "m", 15.0, closed(1, 1e6), "a file reference is labelled strip where its curvature radius exceeds this, headland elsewhere"),

    real("start.lateral_offset_m", "m", 2.0, closed(-50, 50), "initial offset of the tractor from the reference's first point, positive to the left"),
    real("start.heading_error_deg", "deg", 20.0, closed(-180, 180), "initial heading error to the reference's direction, positive counter-clockwise"),

    real("vehicle.wheelbase_m", "m", 1.4, closed(0.5, 5), "wheelbase l of Eq. 1 (the paper's New Holland TZ25DA)"),
    flag("vehicle.four_wheel_drive", false, "Bullet tractor: four-wheel drive with a 3 % front lead instead of rear-wheel drive"),
    real("vehicle.mass_kg", "kg", 850.0, closed(200, 5000), "Bullet tractor: operating mass with the operator (TZ25DA class)"),

    real("terrain.bump_rms_m", "m", 0.03, closed(0, 0.5), "RMS height of the field's bumps"),
    real("terrain.wavelength_min_m", "m", 0.5, closed(0.2, 50), "shortest wavelength of the bumps"),
    real("terrain.wavelength_max_m", "m", 5.0, closed(0.2, 100), "longest wavelength of the bumps"),
    real("terrain.slope", "", 0.0, closed(-0.5, 0.5), "uniform slope dz/dx of the field"),
    real("terrain.side_slope", "", 0.0, closed(-0.5, 0.5), "uniform slope dz/dy of the field"),
    real("terrain.patch_fraction", "", 0.0, closed(0, 0.9), "share of the field covered by patches of terrain.patch_soil"),
    choice("terrain.patch_soil", {"dry", "wet", "mud", "hard"}, "mud", "soil of the patches"),

    flag("implement.enabled", true, "Bullet tractor: the weeding implement's draft on the drawbar"),
    real("implement.draft_n", "N", 350.0, closed(0, 5000), "implement draft on wet grass at 1.5 m/s (scaled by soil and speed)"),

    real("steering.gain", "", 0.95, closed(0.5, 1.5), "Bullet tractor: realized / commanded steering rate of the servo (gain error)"),
    real("steering.lag_s", "s", 0.08, closed(0.001, 1), "Bullet tractor: first-order lag of the steering servo"),
    real("steering.stop_deg", "deg", 40.0, closed(35, 60), "Bullet tractor: mechanical steering stop, beyond the controller's bound"),

    real("kinematic.kappa", "", 1.0, closed(0.05, 1.5), "true longitudinal slip factor κ of the kinematic plant (1 = no slip)"),
    real("kinematic.mu", "", 1.0, closed(0.05, 1.5), "true steering slip factor μ of the kinematic plant (1 = no slip)"),

    integer("nmpc.horizon", 15, closed(2, 60), "prediction horizon N, in sample periods (Sec. 4.1)"),
    real("nmpc.weight_x", "1/m^2", 1.0, closed(0, 1e6), "stage weight on the x position error (D of Eq. 5)"),
    real("nmpc.weight_y", "1/m^2", 1.0, closed(0, 1e6), "stage weight on the y position error (D of Eq. 5)"),
    real("nmpc.weight_u1", "s^2/m^2", 5.0, closed(0, 1e6), "stage weight on the wheel speed's deviation from the MHE's estimate"),
    real("nmpc.weight_u2", "s^2/rad^2", 5.0, closed(0, 1e6), "stage weight on the steering rate"),
    real("nmpc.terminal_weight_x", "1/m^2", 10.0, closed(0, 1e6), "terminal weight on the x position error (E of Eq. 5)"),
    real("nmpc.terminal_weight_y", "1/m^2", 10.0, closed(0, 1e6), "terminal weight on the y position error (E of Eq. 5)"),
    real("nmpc.steer_rate_max_degps", "deg/s", 35.0, closed(1, 180), "bound on the steering rate |u2|"),
    real("nmpc.steer_angle_max_deg", "deg", 35.0, closed(1, 89), "soft bound on the steering angle |δ|"),
    real("nmpc.speed_min_mps", "m/s", 0.0, closed(-5, 10), "lower bound on the wheel speed u1"),
    real("nmpc.speed_max_mps", "m/s", 2.0, closed(0, 10), "upper bound on the wheel speed u1 (NMPC and the baselines): above it soft soil digs the wheels in rather than pulls"),
    real("nmpc.soft_penalty", "1/rad", 1000.0, closed(0, 1e9), "exact-penalty weight on the steering-angle slack"),
    real("nmpc.levenberg_marquardt", "", 0.0, closed(0, 1e6), "Levenberg-Marquardt term added to the Gauss-Newton Hessian's diagonal"),
    integer("nmpc.integrator_steps", 1, closed(1, 100), "RK4 steps per sample interval"),
    flag("nmpc.fixed_params", false, "NMPC and MHE with κ = μ = 1 fixed: the no-adaptation ablation"),
    integer("nmpc.max_qp_iterations", 100, closed(1, 10000), "iteration limit of the QP solver in one sample"),

    integer("mhe.horizon", 15, closed(2, 60), "MHE window M in sample intervals (16 nodes, 3 s at the paper's Ts)"),
    real("mhe.param_min", "", 0.2, closed(0.01, 0.99), "lower bound p_min of κ and μ in the MHE; below it the tractor is stuck or a sensor failed, not slipping"),
    real("mhe.param_max", "", 1.0, closed(1, 3), "upper bound of κ and μ in the MHE; 1 is the paper's geometric bound (no slip)"),
    real("mhe.param_damping", "", -1.0, closed(-1, 1e9), "Levenberg-Marquardt damping on the MHE's κ, μ steps, a random walk of 1/sqrt(damping) per sample; -1 = by plant: 100 on the kinematic plant (the MHE's own model), 1e5 on the Bullet tractor"),
    real("mhe.mu_heuristic_factor", "", 10.0, closed(1, 1000), "factor on μ's arrival weight when fewer than two steering readings exceed 10 deg (Sec. 6)"),
    integer("mhe.max_qp_iterations", 50, closed(1, 10000), "iteration limit of the MHE's QP solver in one sample"),

    real("tracker.steer_gain_1ps", "1/s", 5.0, closed(0.1, 100), "pure pursuit and Stanley: gain of the steering-rate loop on the steering-angle error"),
    real("tracker.progress_gain_1ps", "1/s", 0.5, closed(0, 10), "pure pursuit and Stanley: gain of the wheel speed on the along-track lag behind the time-based reference"),
    real("tracker.lookahead_m", "m", 1.5, closed(0.1, 20), "pure pursuit: lookahead distance at standstill"),
    real("tracker.lookahead_gain_s", "s", 0.5, closed(0, 10), "pure pursuit: lookahead growth with speed"),
    real("tracker.stanley_gain", "1/s", 1.5, closed(0, 50), "Stanley: gain on the front axle's cross-track error"),
    real("tracker.stanley_soft_mps", "m/s", 0.5, closed(0.01, 10), "Stanley: softening speed of the cross-track term"),

    flag("sensors.noise", true, "false = noise-free sensors"),
    real("sensors.gps.sigma_m", "m", 0.03, closed(0, 10), "GPS error standard deviation on each axis (the paper's RTK fix)"),
    real("sensors.gps.antenna_offset_m", "m", 0.4, closed(0, 5), "distance d of the GPS antenna behind the rear axle (Eq. 6)"),
    real("sensors.gps.dropout_start_s", "s", -1.0, closed(-1, 3600), "start of a GPS dropout (fixes flagged invalid); negative = none"),
    real("sensors.gps.dropout_duration_s", "s", 0.0, closed(0, 3600), "length of the GPS dropout"),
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
    real("sensors.steer_angle.bias_rad", "rad", 0.0, closed(-0.5, 0.5), "fault: calibration offset of the steering potentiometer, added to its reading"),
    real("sensors.steer_angle.scale", "", 1.0, closed(0, 10), "fault: gain error of the steering potentiometer (reading = scale · δ + bias + noise)"),
    real("sensors.steer_angle.stuck_start_s", "s", -1.0, closed(-1, 3600), "fault: the potentiometer's reading freezes from here; negative = never"),
    real("sensors.steer_angle.stuck_duration_s", "s", 0.0, closed(0, 3600), "fault: how long the potentiometer stays stuck"),
    real("sensors.wheel_speed.sigma_mps", "m/s", 0.1, closed(0, 5), "wheel-speed sensor noise σ_u1"),
    real("sensors.wheel_speed.bias_mps", "m/s", 0.0, closed(-5, 5), "fault: offset of the wheel-speed sensor, added to its reading"),
    real("sensors.wheel_speed.scale", "", 1.0, closed(0, 10), "fault: gain error of the wheel-speed sensor, e.g. a wrong rolling radius"),
    real("sensors.wheel_speed.stuck_start_s", "s", -1.0, closed(-1, 3600), "fault: the wheel-speed reading freezes from here; negative = never"),
    real("sensors.wheel_speed.stuck_duration_s", "s", 0.0, closed(0, 3600), "fault: how long the wheel-speed sensor stays stuck"),
    real("sensors.steer_rate.sigma_radps", "rad/s", 0.1, closed(0, 5), "steering-rate sensor noise σ_u2"),
    real("sensors.steer_rate.bias_radps", "rad/s", 0.0, closed(-1, 1), "fault: offset of the steering-rate sensor, added to its reading"),
    real("sensors.steer_rate.scale", "", 1.0, closed(0, 10), "fault: gain error of the steering-rate sensor"),
    real("sensors.steer_rate.stuck_start_s", "s", -1.0, closed(-1, 3600), "fault: the steering-rate reading freezes from here; negative = never"),
    real("sensors.steer_rate.stuck_duration_s", "s", 0.0, closed(0, 3600), "fault: how long the steering-rate sensor stays stuck"),
  };
  // clang-format on
  return keys;
}

const std::vector<Preset>& scenarioPresets() {
  static const std::vector<Preset> presets = {
      {"paper", "the paper's settings on wet, bumpy grass (the defaults)", {}},
      {"dry", "the paper's settings on dry grass", {{"soil", "dry"}}},
      {"mud", "the paper's settings in mud, with four-wheel drive (rear drive alone digs in)", {{"soil", "mud"}, {"vehicle.four_wheel_drive", "true"}}},
      {"hard", "the paper's settings on the hard test surface", {{"soil", "hard"}}},
  };
  return presets;
}

}  // namespace ft
