#include "experiments/run.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "controller/nmpc_controller.h"
#include "controller/path_tracker.h"
#include "engine/random.h"
#include "engine/simulator.h"
#include "estimator/ekf.h"
#include "estimator/mhe_estimator.h"
#include "estimator/truth_estimator.h"
#include "fieldtrack/version.h"
#include "terrain/terrain.h"
#include "vehicle/bullet_tractor.h"

namespace ft {
namespace fs = std::filesystem;

std::string versionString() {
  return std::string("fieldtrack ") + kVersion + " (" + kGitCommit + ", " + kBuildFlavour + ")";
}

NmpcOptions nmpcOptionsFrom(const Scenario& sc) {
  NmpcOptions o;
  o.horizon = static_cast<int>(sc.getInt("nmpc.horizon"));
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.integrator_steps = static_cast<int>(sc.getInt("nmpc.integrator_steps"));
  o.weight_x = sc.getDouble("nmpc.weight_x");
  o.weight_y = sc.getDouble("nmpc.weight_y");
  o.weight_u1 = sc.getDouble("nmpc.weight_u1");
  o.weight_u2 = sc.getDouble("nmpc.weight_u2");
  o.terminal_weight_x = sc.getDouble("nmpc.terminal_weight_x");
  o.terminal_weight_y = sc.getDouble("nmpc.terminal_weight_y");
  o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
  o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
  o.speed_min_mps = sc.getDouble("nmpc.speed_min_mps");
  o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
  o.soft_penalty = sc.getDouble("nmpc.soft_penalty");
  o.levenberg_marquardt = sc.getDouble("nmpc.levenberg_marquardt");
  o.max_qp_iterations = static_cast<int>(sc.getInt("nmpc.max_qp_iterations"));
  o.max_failures = o.horizon;
  if (o.speed_min_mps > o.speed_max_mps) {
    throw ScenarioError("scenario", "nmpc.speed_min_mps",
                        "must not exceed nmpc.speed_max_mps (" + sc.text("nmpc.speed_max_mps") +
                            " m/s), found " + sc.text("nmpc.speed_min_mps"));
  }
  return o;
}

namespace {

/// The fault keys of one actuation sensor (sensors.<sensor>.bias_*, scale, stuck_*).
ScalarSensorFaultOptions sensorFaultFrom(const Scenario& sc, const std::string& sensor,
                                         const std::string& bias_key) {
  ScalarSensorFaultOptions f;
  f.bias = sc.getDouble("sensors." + sensor + "." + bias_key);
  f.scale = sc.getDouble("sensors." + sensor + ".scale");
  f.stuck_start_s = sc.getDouble("sensors." + sensor + ".stuck_start_s");
  f.stuck_duration_s = sc.getDouble("sensors." + sensor + ".stuck_duration_s");
  return f;
}

}  // namespace

KinematicPlantOptions kinematicPlantOptionsFrom(const Scenario& sc) {
  KinematicPlantOptions o;
  o.kappa = sc.getDouble("kinematic.kappa");
  o.mu = sc.getDouble("kinematic.mu");
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  o.sensors.noise = sc.getBool("sensors.noise");
  o.sensors.gps.sigma_m = sc.getDouble("sensors.gps.sigma_m");
  o.sensors.steer_angle_sigma_rad = sc.getDouble("sensors.steer_angle.sigma_rad");
  o.sensors.wheel_speed_sigma_mps = sc.getDouble("sensors.wheel_speed.sigma_mps");
  o.sensors.steer_rate_sigma_radps = sc.getDouble("sensors.steer_rate.sigma_radps");
  o.sensors.gps.dropout_start_s = sc.getDouble("sensors.gps.dropout_start_s");
  o.sensors.gps.dropout_duration_s = sc.getDouble("sensors.gps.dropout_duration_s");
  o.sensors.steer_angle_fault = sensorFaultFrom(sc, "steer_angle", "bias_rad");
  o.sensors.wheel_speed_fault = sensorFaultFrom(sc, "wheel_speed", "bias_mps");
  o.sensors.steer_rate_fault = sensorFaultFrom(sc, "steer_rate", "bias_radps");
  return o;
}

PathTrackerOptions pathTrackerOptionsFrom(const Scenario& sc) {
  PathTrackerOptions o;
  o.law = sc.getString("controller") == "stanley" ? PathTrackerOptions::Law::kStanley
                                                  : PathTrackerOptions::Law::kPurePursuit;
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
  o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
  o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.steer_gain_1ps = sc.getDouble("tracker.steer_gain_1ps");
  o.progress_gain_1ps = sc.getDouble("tracker.progress_gain_1ps");
  o.lookahead_m = sc.getDouble("tracker.lookahead_m");
  o.lookahead_gain_s = sc.getDouble("tracker.lookahead_gain_s");
  o.stanley_gain = sc.getDouble("tracker.stanley_gain");
  o.stanley_soft_mps = sc.getDouble("tracker.stanley_soft_mps");
  return o;
}

MheOptions mheOptionsFrom(const Scenario& sc) {
  MheOptions o;
  o.horizon = static_cast<int>(sc.getInt("mhe.horizon"));
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.integrator_steps = static_cast<int>(sc.getInt("nmpc.integrator_steps"));
  o.gps_sigma_m = sc.getDouble("sensors.gps.sigma_m");
  o.steer_angle_sigma_rad = sc.getDouble("sensors.steer_angle.sigma_rad");
  o.wheel_speed_sigma_mps = sc.getDouble("sensors.wheel_speed.sigma_mps");
  o.steer_rate_sigma_radps = sc.getDouble("sensors.steer_rate.sigma_radps");
  o.param_min = sc.getDouble("mhe.param_min");
  o.param_max = sc.getDouble("mhe.param_max");
  o.levenberg_marquardt_params = sc.getDouble("mhe.param_damping");
  if (o.levenberg_marquardt_params < 0.0) {
    // By plant. On the Bullet tractor the window's p otherwise follows what the kinematic model
    // cannot explain (the antenna swaying 7.5 cm RMS on the roll bar over bumps, yaw kicks), and a
    // dip of mu to 0.3 on a strip triples the NMPC's steering gain and sets it weaving. Paper
    // scenario, 8 seeds, median strip mean: 0.28 m with 100, 0.19 m with 1e4, 0.17 m with 1e5.
    // kappa, observed with a Hessian of 1e5-1e6 on a strip, still follows within seconds. On the
    // kinematic plant the model is exact and the damping only slows convergence (strip median
    // 0.062 m with 100, 0.081 m with 1e5).
    o.levenberg_marquardt_params = sc.getString("plant") == "bullet" ? 1e5 : 100.0;
  }
  o.mu_heuristic_factor = sc.getDouble("mhe.mu_heuristic_factor");
  o.max_qp_iterations = static_cast<int>(sc.getInt("mhe.max_qp_iterations"));
  for (const char* key : {"sensors.gps.sigma_m", "sensors.steer_angle.sigma_rad",
                          "sensors.wheel_speed.sigma_mps", "sensors.steer_rate.sigma_radps"}) {
    if (!(sc.getDouble(key) > 0.0)) {
      throw ScenarioError("scenario", key,
                          std::string("key '") + key +
                              "': the MHE weighs measurements by 1/sigma^2, so every sensor "
                              "sigma must be positive; found " +
                              sc.text(key) +
                              " (use sensors.noise=false for noise-free measurements)");
    }
  }
  return o;
}

EkfOptions ekfOptionsFrom(const Scenario& sc) {
  const MheOptions m = mheOptionsFrom(sc);
  EkfOptions o;
  o.sample_period_s = m.sample_period_s;
  o.integrator_steps = m.integrator_steps;
  o.gps_sigma_m = m.gps_sigma_m;
  o.steer_angle_sigma_rad = m.steer_angle_sigma_rad;
  o.wheel_speed_sigma_mps = m.wheel_speed_sigma_mps;
  o.steer_rate_sigma_radps = m.steer_rate_sigma_radps;
  o.param_min = m.param_min;
  return o;
}

MetricsOptions metricsOptionsFrom(const Scenario& sc) {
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

SoilType soilFrom(const Scenario& sc, const std::string& key) {
  const std::optional<SoilType> t = soilFromName(sc.getString(key));
  if (!t) throw ScenarioError("scenario", key, "unknown soil '" + sc.getString(key) + "'");
  return *t;
}

}  // namespace

TerrainOptions terrainOptionsFrom(const Scenario& sc, const Reference& reference) {
  TerrainOptions o;
  o.seed = deriveSeed(static_cast<std::uint64_t>(sc.getInt("seed")), "terrain");
  // The field covers the reference plus margins, centred on it (the Bullet origin).
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const ReferencePoint& p : reference.points()) {
    lo = lo.cwiseMin(Eigen::Vector2d(p.x_m, p.y_m));
    hi = hi.cwiseMax(Eigen::Vector2d(p.x_m, p.y_m));
  }
  const double margin = 12.0 + std::abs(sc.getDouble("start.lateral_offset_m"));
  o.centre_x_m = 0.5 * (lo.x() + hi.x());
  o.centre_y_m = 0.5 * (lo.y() + hi.y());
  o.size_x_m = hi.x() - lo.x() + 2 * margin;
  o.size_y_m = hi.y() - lo.y() + 2 * margin;
  o.bump_rms_m = sc.getDouble("terrain.bump_rms_m");
  o.wavelength_min_m = sc.getDouble("terrain.wavelength_min_m");
  o.wavelength_max_m = sc.getDouble("terrain.wavelength_max_m");
  if (o.wavelength_max_m < o.wavelength_min_m) {
    throw ScenarioError("scenario", "terrain.wavelength_max_m",
                        "must not be below terrain.wavelength_min_m (" +
                            sc.text("terrain.wavelength_min_m") + " m)");
  }
  o.slope = sc.getDouble("terrain.slope");
  o.side_slope = sc.getDouble("terrain.side_slope");
  o.base_soil = soilFrom(sc, "soil");
  o.patch_soil = soilFrom(sc, "terrain.patch_soil");
  o.patch_fraction = sc.getDouble("terrain.patch_fraction");
  return o;
}

TractorOptions tractorOptionsFrom(const Scenario& sc) {
  TractorOptions o;
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.mass_kg = sc.getDouble("vehicle.mass_kg");
  o.driveline.four_wheel_drive = sc.getBool("vehicle.four_wheel_drive");
  o.implement.enabled = sc.getBool("implement.enabled");
  o.implement.draft_n = sc.getDouble("implement.draft_n");
  o.implement.reference_speed_mps = sc.getDouble("reference.speed_mps");
  o.steering.gain = sc.getDouble("steering.gain");
  o.steering.lag_s = sc.getDouble("steering.lag_s");
  o.steering.stop_rad = sc.getRadians("steering.stop_deg");
  o.actuation_period_s = sc.getDouble("actuation.period_s");
  o.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  o.antenna_height_m = sc.getDouble("sensors.gps.antenna_height_m");
  SensorSuiteOptions& s = o.sensors;
  s.noise = sc.getBool("sensors.noise");
  s.steer_angle_sigma_rad = sc.getDouble("sensors.steer_angle.sigma_rad");
  s.wheel_speed_sigma_mps = sc.getDouble("sensors.wheel_speed.sigma_mps");
  s.steer_rate_sigma_radps = sc.getDouble("sensors.steer_rate.sigma_radps");
  s.steer_angle_fault = sensorFaultFrom(sc, "steer_angle", "bias_rad");
  s.wheel_speed_fault = sensorFaultFrom(sc, "wheel_speed", "bias_mps");
  s.steer_rate_fault = sensorFaultFrom(sc, "steer_rate", "bias_radps");
  GpsErrorOptions& g = s.gps;
  g.sigma_m = sc.getDouble("sensors.gps.sigma_m");
  g.tail_probability = sc.getDouble("sensors.gps.tail_probability");
  g.tail_scale = sc.getDouble("sensors.gps.tail_scale");
  g.multipath_sigma_m = sc.getDouble("sensors.gps.multipath_sigma_m");
  g.multipath_tau_s = sc.getDouble("sensors.gps.multipath_tau_s");
  g.float_rate_per_s = sc.getDouble("sensors.gps.float_rate_per_s");
  g.float_duration_mean_s = sc.getDouble("sensors.gps.float_duration_s");
  g.float_sigma_m = sc.getDouble("sensors.gps.float_sigma_m");
  g.dropout_rate_per_s = sc.getDouble("sensors.gps.dropout_rate_per_s");
  g.dropout_duration_mean_s = sc.getDouble("sensors.gps.dropout_mean_s");
  g.dropout_start_s = sc.getDouble("sensors.gps.dropout_start_s");
  g.dropout_duration_s = sc.getDouble("sensors.gps.dropout_duration_s");
  return o;
}

Reference referenceFrom(const Scenario& sc) {
  const std::string file = sc.getString("reference.file");
  try {
    if (!file.empty()) {
      return Reference::fromCsv(file, sc.getDouble("reference.speed_mps"),
                                sc.getDouble("reference.strip_min_radius_m"));
    }
    PaperPatternOptions o;
    o.strips = static_cast<int>(sc.getInt("reference.strips"));
    o.strip_length_m = sc.getDouble("reference.strip_length_m");
    o.strip_spacing_m = sc.getDouble("reference.strip_spacing_m");
    o.turn_radius_m = sc.getDouble("reference.turn_radius_m");
    o.curve_amplitude_m = sc.getDouble("reference.curve_amplitude_m");
    o.transition_length_m = sc.getDouble("reference.transition_length_m");
    o.speed_mps = sc.getDouble("reference.speed_mps");
    return Reference::paperPattern(o);
  } catch (const ReferenceError& e) {
    throw ScenarioError("scenario", file.empty() ? "reference" : "reference.file", e.what());
  }
}

RunResult runScenario(const Scenario& sc, const LoopHooks& hooks) {
  const Reference reference = referenceFrom(sc);
  const std::uint64_t seed = static_cast<std::uint64_t>(sc.getInt("seed"));
  const NmpcOptions nmpc_options = nmpcOptionsFrom(sc);
  const KinematicModel model(sc.getDouble("vehicle.wheelbase_m"),
                             sc.getDouble("sensors.gps.antenna_offset_m"));
  const bool fixed_params = sc.getBool("nmpc.fixed_params");

  const Eigen::Vector3d start = reference.startPose(sc.getDouble("start.lateral_offset_m"),
                                                    sc.getRadians("start.heading_error_deg"));
  const StateVec x0(start(0), start(1), start(2), 0.0);

  std::unique_ptr<Plant> plant;
  std::unique_ptr<Terrain> terrain;
  const std::string plant_name = sc.getString("plant");
  if (plant_name == "kinematic") {
    plant = std::make_unique<KinematicPlant>(kinematicPlantOptionsFrom(sc), x0, seed);
  } else if (plant_name == "bullet") {
    terrain = std::make_unique<Terrain>(terrainOptionsFrom(sc, reference));
    StateVec x0_ground = x0;
    plant = std::make_unique<BulletTractor>(tractorOptionsFrom(sc), *terrain, x0_ground, seed);
  } else {
    throw ScenarioError("scenario", "plant",
                        "'" + plant_name + "' is not available in this build yet");
  }
  std::unique_ptr<Estimator> estimator;
  const std::string estimator_name = sc.getString("estimator");
  if (estimator_name == "truth") {
    estimator = std::make_unique<TruthEstimator>(fixed_params);
  } else if (estimator_name == "mhe") {
    estimator = std::make_unique<MheEstimator>(model, mheOptionsFrom(sc), fixed_params);
  } else if (estimator_name == "ekf") {
    estimator = std::make_unique<EkfEstimator>(model, ekfOptionsFrom(sc), fixed_params);
  } else {
    throw ScenarioError("scenario", "estimator",
                        "'" + estimator_name + "' is not available in this build yet");
  }
  std::unique_ptr<Controller> controller;
  const std::string controller_name = sc.getString("controller");
  if (controller_name == "nmpc") {
    controller = std::make_unique<NmpcController>(model, nmpc_options, reference, fixed_params);
  } else if (controller_name == "pure_pursuit" || controller_name == "stanley") {
    controller = std::make_unique<PathTracker>(pathTrackerOptionsFrom(sc), reference, fixed_params);
  } else {
    throw ScenarioError("scenario", "controller",
                        "'" + controller_name + "' is not available in this build yet");
  }

  SimulatorOptions so;
  so.physics_rate_hz = sc.getDouble("physics.rate_hz");
  so.actuation_period_s = sc.getDouble("actuation.period_s");
  so.sample_period_s = sc.getDouble("sample.period_s");
  const double duration = sc.getDouble("duration_s");
  so.duration_s = duration > 0.0 ? duration : reference.duration_s();
  so.latency =
      sc.getString("latency.mode") == "measured" ? LatencyMode::kMeasured : LatencyMode::kNextTick;
  RunResult r;
  Simulator sim = [&]() {
    try {
      return Simulator(so, *plant, *estimator, *controller, r.recorder);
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
  r.metrics = computeMetrics(r.recorder.samples(), reference, metricsOptionsFrom(sc));
  r.estimator_name = estimator->name();
  r.controller_name = controller->name();
  r.estimator_has_phases = estimator->hasPhases();
  r.controller_has_phases = controller->hasPhases();
  return r;
}

namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json statsJson(const ErrorStats& s) {
  return Json{{"mean", number(s.mean)},
              {"rms", number(s.rms)},
              {"p95", number(s.p95)},
              {"max", number(s.max)},
              {"count", s.count}};
}

Json segmentJson(const SegmentStats& s) {
  return Json{{"all", statsJson(s.all)},
              {"strips", statsJson(s.strips)},
              {"headlands", statsJson(s.headlands)}};
}

Json signedJson(const SignedStats& s) {
  return Json{{"mean", number(s.mean)}, {"sd", number(s.sd)}, {"count", s.count}};
}

Json segmentJson(const SegmentSignedStats& s) {
  return Json{{"all", signedJson(s.all)},
              {"strips", signedJson(s.strips)},
              {"headlands", signedJson(s.headlands)}};
}

Json phaseJson(const PhaseStats& s) {
  return Json{{"mean", s.mean}, {"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
}

std::vector<double> column(const std::vector<SampleRecord>& v, double PhaseTimes::*field) {
  std::vector<double> out;
  out.reserve(v.size());
  for (const SampleRecord& r : v) out.push_back(r.times.*field);
  return out;
}

void writeFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace

Json summaryJson(const Scenario& sc, const RunResult& r) {
  const RunMetrics& m = r.metrics;
  Json j;
  j["schema_version"] = 1;
  j["fieldtrack_version"] = versionString();
  j["scenario"] = sc.toJson();
  j["seed"] = sc.getInt("seed");
  j["plant"] = sc.getString("plant");
  j["estimator"] = r.estimator_name;
  j["controller"] = r.controller_name;
  j["duration_s"] = r.duration_s;
  j["realtime_factor"] = r.realtime_factor;
  j["samples"] = r.recorder.samples().size();
  j["tracking"] = {
      {"scoring_start_s", sc.getDouble("scoring.start_s")},
      {"time_error_true_m", segmentJson(m.time_error_true)},
      {"time_error_est_m", segmentJson(m.time_error_est)},
      {"cross_track_true_m", segmentJson(m.cross_track_true)},
      {"along_track_true_m", segmentJson(m.along_track_true)},
      {"lateral_true_m", segmentJson(m.lateral_true)},
      {"approach", {{"duration_s", m.approach_duration_s}, {"max_m", m.approach_max_m}}}};
  j["estimation"] = {{"beta_rmse_rad", number(m.beta_rmse_rad)},
                     {"kappa_rmse", number(m.kappa_rmse)},
                     {"kappa_mae_strips", number(m.kappa_mae_strips)},
                     {"kappa_mae_strips_window", number(m.kappa_mae_strips_window)},
                     {"mu_rmse_turns", number(m.mu_rmse_turns)},
                     {"param_bound_violations", m.param_bound_violations},
                     {"param_max_excess", m.param_max_excess}};
  j["truth"] = {{"kappa_mean", number(m.truth_kappa_mean)},
                {"mu_mean_turns", number(m.truth_mu_mean_turns)}};
  j["constraints"] = {{"steering_angle_violations", m.steering_angle_violations},
                      {"plan_steering_angle_violations", m.plan_steer_angle_violations},
                      {"plan_steering_rate_violations", m.plan_steer_rate_violations}};
  Json timing = Json::object();
  const auto& s = r.recorder.samples();
  if (r.estimator_has_phases) {
    timing["mhe_preparation"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::estimator_preparation_us)));
    timing["mhe_estimation"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::estimator_estimation_us)));
  }
  if (r.controller_has_phases) {
    timing["nmpc_preparation"] =
        phaseJson(phaseStats(column(s, &PhaseTimes::controller_preparation_us)));
    timing["nmpc_feedback"] = phaseJson(phaseStats(column(s, &PhaseTimes::controller_feedback_us)));
  }
  j["timing_us"] = timing;
  j["solver"] = {{"qp_failures", m.qp_failures}, {"safe_stop", m.safe_stop}};
  j["notes"] = m.notes;
  return j;
}

void writeRunDirectory(const std::string& dir, const Scenario& sc, const RunResult& r) {
  const fs::path d(dir);
  fs::create_directories(d);
  fs::remove(d / "summary.json");

  std::string csv =
      "t_s,segment,ref_x_m,ref_y_m,true_x_m,true_y_m,est_x_m,est_y_m,true_heading_rad,"
      "est_heading_rad,true_delta_rad,est_delta_rad,true_kappa,est_kappa,true_mu,est_mu,"
      "cmd_u1_mps,cmd_u2_radps,true_u1_mps,true_u2_radps,meas_gps_x_m,meas_gps_y_m,gps_valid,"
      "meas_delta_rad,meas_u1_mps,meas_u2_radps,time_error_true_m,time_error_est_m,"
      "cross_track_true_m,qp_status,qp_iterations,active_constraints,slack_rad,fallback,"
      "est_qp_status,est_qp_iterations,est_chi2,along_track_true_m,lateral_true_m\n";
  char line[1024];
  const auto& samples = r.recorder.samples();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const SampleRecord& s = samples[k];
    const SampleDerived& d = r.metrics.derived[k];
    std::snprintf(
        line, sizeof line,
        "%.3f,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
        "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%.10g,%.10g,"
        "%.10g,%.10g,%d,%d,%d,%.10g,%d,%d,%d,%.10g,%.10g,%.10g\n",
        s.t_s, segmentName(d.segment), d.ref.x_m, d.ref.y_m, s.truth.x(Ix::x), s.truth.x(Ix::y),
        s.estimate.x(Ix::x), s.estimate.x(Ix::y), s.truth.x(Ix::beta), s.estimate.x(Ix::beta),
        s.truth.x(Ix::delta), s.estimate.x(Ix::delta), s.truth.kappa, s.estimate.p(Ix::p_kappa),
        s.truth.mu, s.estimate.p(Ix::p_mu), s.command.u1_mps, s.command.u2_radps, s.truth.u1_mps,
        s.truth.u2_radps, s.y.gps_W_m(0), s.y.gps_W_m(1), s.y.gps_valid ? 1 : 0, s.y.delta_rad,
        s.y.u1_mps, s.y.u2_radps, d.time_error_true_m, d.time_error_est_m, d.cross_track_true_m,
        s.controller.qp_status, s.controller.qp_iterations, s.controller.active_constraints,
        s.controller.slack_rad, s.controller.fallback ? 1 : 0, s.estimator.qp_status,
        s.estimator.qp_iterations, s.estimator.chi2, d.along_track_true_m, d.lateral_true_m);
    csv += line;
  }
  writeFileAtomically(d / "samples.csv", csv);

  std::string timing =
      "t_s,mhe_estimation_us,mhe_preparation_us,nmpc_feedback_us,nmpc_preparation_us\n";
  for (const SampleRecord& s : samples) {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f,%.3f\n", s.t_s,
                  s.times.estimator_estimation_us, s.times.estimator_preparation_us,
                  s.times.controller_feedback_us, s.times.controller_preparation_us);
    timing += line;
  }
  writeFileAtomically(d / "timing.csv", timing);
  writeFileAtomically(d / "scenario.yaml", sc.toYaml(versionString() + "\nterrain generator " +
                                                     Terrain::generatorVersion()));
  writeFileAtomically(d / "summary.json", summaryJson(sc, r).dump(2) + "\n");
}

}  // namespace ft
