#include "vehicle/plant_registry.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "engine/random.h"
#include "terrain/terrain.h"
#include "vehicle/bullet_tractor.h"
#include "vehicle/kinematic_plant.h"

namespace ft {
namespace {

using namespace keys;

/// The fault keys of one actuation sensor (sensors.<sensor>.bias_*, scale, stuck_*).
ScalarSensorFaultOptions sensorFaultFrom(const ScenarioReader& sc, const std::string& sensor,
                                         const std::string& bias_key) {
  ScalarSensorFaultOptions f;
  f.bias = sc.getDouble("sensors." + sensor + "." + bias_key);
  f.scale = sc.getDouble("sensors." + sensor + ".scale");
  f.stuck_start_s = sc.getDouble("sensors." + sensor + ".stuck_start_s");
  f.stuck_duration_s = sc.getDouble("sensors." + sensor + ".stuck_duration_s");
  f.stale_start_s = sc.getDouble("sensors." + sensor + ".stale_start_s");
  f.stale_duration_s = sc.getDouble("sensors." + sensor + ".stale_duration_s");
  f.nonfinite_start_s = sc.getDouble("sensors." + sensor + ".nonfinite_start_s");
  f.nonfinite_duration_s = sc.getDouble("sensors." + sensor + ".nonfinite_duration_s");
  f.nonfinite_inf = sc.getBool("sensors." + sensor + ".nonfinite_inf");
  return f;
}

/// What both plants' sensor suites take from the scenario: noise, sigmas, the scheduled GPS
/// dropout and the faults of the three actuation sensors.
void sensorsFrom(const ScenarioReader& sc, SensorSuiteOptions& s) {
  s.noise = sc.getBool("sensors.noise");
  s.gps.position_error = sc.getBool("sensors.gps.noise");
  s.steer_angle_noise = sc.getBool("sensors.steer_angle.noise");
  s.wheel_speed_noise = sc.getBool("sensors.wheel_speed.noise");
  s.steer_rate_noise = sc.getBool("sensors.steer_rate.noise");
  s.gps.sigma_m = sc.getDouble("sensors.gps.sigma_m");
  s.gps.dropout_start_s = sc.getDouble("sensors.gps.dropout_start_s");
  s.gps.dropout_duration_s = sc.getDouble("sensors.gps.dropout_duration_s");
  s.gps.float_start_s = sc.getDouble("sensors.gps.float_start_s");
  s.gps.float_episode_s = sc.getDouble("sensors.gps.float_episode_s");
  s.gps.float_bias_x_m = sc.getDouble("sensors.gps.float_bias_x_m");
  s.gps.float_bias_y_m = sc.getDouble("sensors.gps.float_bias_y_m");
  s.gps.jump_start_s = sc.getDouble("sensors.gps.jump_start_s");
  s.gps.jump_duration_s = sc.getDouble("sensors.gps.jump_duration_s");
  s.gps.jump_x_m = sc.getDouble("sensors.gps.jump_x_m");
  s.gps.jump_y_m = sc.getDouble("sensors.gps.jump_y_m");
  s.gps.stale_start_s = sc.getDouble("sensors.gps.stale_start_s");
  s.gps.stale_duration_s = sc.getDouble("sensors.gps.stale_duration_s");
  s.gps.nonfinite_start_s = sc.getDouble("sensors.gps.nonfinite_start_s");
  s.gps.nonfinite_duration_s = sc.getDouble("sensors.gps.nonfinite_duration_s");
  s.steer_angle_sigma_rad = sc.getDouble("sensors.steer_angle.sigma_rad");
  s.wheel_speed_sigma_mps = sc.getDouble("sensors.wheel_speed.sigma_mps");
  s.steer_rate_sigma_radps = sc.getDouble("sensors.steer_rate.sigma_radps");
  s.steer_angle_fault = sensorFaultFrom(sc, "steer_angle", "bias_rad");
  s.wheel_speed_fault = sensorFaultFrom(sc, "wheel_speed", "bias_mps");
  s.steer_rate_fault = sensorFaultFrom(sc, "steer_rate", "bias_radps");
}

SoilType soilFrom(const ScenarioReader& sc, const std::string& key) {
  const std::optional<SoilType> t = soilFromName(sc.getString(key));
  if (!t) throw ScenarioError("scenario", key, "unknown soil '" + sc.getString(key) + "'");
  return *t;
}

/// The Bullet tractor on a field of its own: the terrain is built first and outlives the tractor.
class BulletPlant final : public Plant {
 public:
  BulletPlant(const TerrainOptions& terrain, const TractorOptions& tractor, const StateVec& x0,
              std::uint64_t seed)
      : terrain_(terrain), tractor_(tractor, terrain_, x0, seed) {}

  void actuate(const Command& cmd) override { tractor_.actuate(cmd); }
  void step(double dt_s) override { tractor_.step(dt_s); }
  Measurement sample() override { return tractor_.sample(); }
  Truth truth() const override { return tractor_.truth(); }
  double time_s() const override { return tractor_.time_s(); }

 private:
  Terrain terrain_;
  BulletTractor tractor_;
};

PlantComponent kinematicComponent() {
  PlantComponent c;
  c.name = "kinematic";
  c.description = "the paper's kinematic slip model (Eq. 1) with constant kappa and mu";
  // clang-format off
  c.keys = {
    real("kinematic.kappa", "", 1.0, closed(0.05, 1.5), "true longitudinal slip factor κ of the kinematic plant (1 = no slip)"),
    real("kinematic.mu", "", 1.0, closed(0.05, 1.5), "true steering slip factor μ of the kinematic plant (1 = no slip)"),
  };
  // clang-format on
  c.make = [](const ScenarioReader& sc, const PlantContext& ctx) -> std::unique_ptr<Plant> {
    return std::make_unique<KinematicPlant>(kinematicPlantOptionsFrom(sc), ctx.x0, ctx.seed);
  };
  return c;
}

PlantComponent bulletComponent() {
  PlantComponent c;
  c.name = "bullet";
  c.description = "the Bullet rigid-body tractor with tire-soil forces on a seeded bumpy field";
  // clang-format off
  c.keys = {
    flag("vehicle.four_wheel_drive", false, "Bullet tractor: four-wheel drive with a 3 % front lead instead of rear-wheel drive"),
    flag("vehicle.ideal_speed_loop", false, "Bullet tractor: an ideal wheel-speed loop, the driven axles at exactly the commanded wheel speed every physics tick (no PID error, pedal lag or torque limit): the error budget's counterfactual"),
    real("vehicle.mass_kg", "kg", 850.0, closed(200, 5000), "Bullet tractor: operating mass with the operator (TZ25DA class)"),

    real("terrain.bump_rms_m", "m", 0.03, closed(0, 0.5), "RMS height of the field's bumps"),
    real("terrain.wavelength_min_m", "m", 0.5, closed(0.2, 50), "shortest wavelength of the bumps"),
    real("terrain.wavelength_max_m", "m", 5.0, closed(0.2, 100), "longest wavelength of the bumps"),
    real("terrain.slope", "", 0.0, closed(-0.5, 0.5), "uniform slope dz/dx of the field"),
    real("terrain.side_slope", "", 0.0, closed(-0.5, 0.5), "uniform slope dz/dy of the field"),
    real("terrain.patch_fraction", "", 0.0, closed(0, 0.9), "share of the field covered by patches of terrain.patch_soil"),
    choice("terrain.patch_soil", soilRegistry().names(), "mud", "soil of the patches"),

    flag("implement.enabled", true, "Bullet tractor: the weeding implement's draft on the drawbar"),
    real("implement.draft_n", "N", 350.0, closed(0, 5000), "implement draft on wet grass at 1.5 m/s (scaled by soil and speed)"),

    real("steering.gain", "", 0.95, closed(0.5, 1.5), "Bullet tractor: realized / commanded steering rate of the servo (gain error)"),
    real("steering.lag_s", "s", 0.08, closed(0.001, 1), "Bullet tractor: first-order lag of the steering servo"),
    real("steering.stop_deg", "deg", 40.0, closed(35, 60), "Bullet tractor: mechanical steering stop, beyond the controller's bound"),

    real("sensors.imu.mount_x_m", "m", 0.0, closed(-3, 3), "Bullet tractor: IMU mounting point ahead of the rear-axle centre (vehicle frame)"),
    real("sensors.imu.mount_y_m", "m", 0.0, closed(-2, 2), "Bullet tractor: IMU mounting point left of the rear-axle centre"),
    real("sensors.imu.mount_z_m", "m", 0.5, closed(-1, 3), "Bullet tractor: IMU mounting point above the rear-axle centre (under the seat)"),
    real("sensors.gyro.noise_density", "rad/s/sqrt(Hz)", 3e-4, closed(0, 1), "Bullet tractor: gyro white-noise density; the mean over Ts has σ = density / sqrt(Ts)"),
    real("sensors.gyro.bias_walk", "rad/s/sqrt(s)", 2e-5, closed(0, 1), "Bullet tractor: gyro bias instability, a random walk of this density"),
    real("sensors.gyro.bias_radps", "rad/s", 0.0, closed(-1, 1), "fault: offset of the gyro, added to each axis' reading"),
    real("sensors.gyro.scale", "", 1.0, closed(0, 10), "fault: scale error of the gyro, on each axis"),
  };
  // clang-format on
  append(c.keys, sensorFaultWindows("sensors.gyro", "the gyro", "the gyro's readings freeze",
                                    "its last readings held"));
  // clang-format off
  append(c.keys, {
    real("sensors.accel.noise_density", "m/s^2/sqrt(Hz)", 2e-3, closed(0, 10), "Bullet tractor: accelerometer white-noise density; the mean over Ts has σ = density / sqrt(Ts)"),
    real("sensors.accel.bias_walk", "m/s^2/sqrt(s)", 2e-4, closed(0, 10), "Bullet tractor: accelerometer bias instability, a random walk of this density"),
    real("sensors.accel.bias_mps2", "m/s^2", 0.0, closed(-10, 10), "fault: offset of the accelerometer, added to each axis' reading"),
    real("sensors.accel.scale", "", 1.0, closed(0, 10), "fault: scale error of the accelerometer, on each axis"),
  });
  // clang-format on
  append(c.keys, sensorFaultWindows("sensors.accel", "the accelerometer",
                                    "the accelerometer's readings freeze", "its last readings held"));
  c.make = [](const ScenarioReader& sc, const PlantContext& ctx) -> std::unique_ptr<Plant> {
    return std::make_unique<BulletPlant>(
        terrainOptionsFrom(sc, ctx.reference_min_m, ctx.reference_max_m), tractorOptionsFrom(sc),
        ctx.x0, ctx.seed);
  };
  return c;
}

}  // namespace

PlantRegistry& plantRegistry() {
  static PlantRegistry registry = [] {
    PlantRegistry r("plant");
    r.add(kinematicComponent());
    r.add(bulletComponent());
    return r;
  }();
  return registry;
}

KinematicPlantOptions kinematicPlantOptionsFrom(const ScenarioReader& sc) {
  KinematicPlantOptions o;
  o.kappa = sc.getDouble("kinematic.kappa");
  o.mu = sc.getDouble("kinematic.mu");
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  // The paper's sensors: Gaussian noise, the scheduled dropout and the faults; the GPS error
  // model's heavy tail, multipath, float episodes and random dropouts are the tractor's.
  sensorsFrom(sc, o.sensors);
  return o;
}

TerrainOptions terrainOptionsFrom(const ScenarioReader& sc, const Eigen::Vector2d& lo,
                                  const Eigen::Vector2d& hi) {
  TerrainOptions o;
  o.seed = deriveSeed(static_cast<std::uint64_t>(sc.getInt("seed")), "terrain");
  const double margin = 12.0 + std::abs(sc.getDouble("start.lateral_offset_m"));
  o.centre_x_m = 0.5 * (lo.x() + hi.x());
  o.centre_y_m = 0.5 * (lo.y() + hi.y());
  o.size_x_m = hi.x() - lo.x() + 2 * margin;
  o.size_y_m = hi.y() - lo.y() + 2 * margin;
  if (!(o.size_x_m * o.size_y_m <= kMaxFieldArea_m2)) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the field around the reference is %.0f m x %.0f m = %.1f ha, beyond the "
                  "terrain's cap of %.0f ha (its 0.1 m height cells take about 750 MB per km^2); "
                  "use a shorter or narrower reference",
                  o.size_x_m, o.size_y_m, o.size_x_m * o.size_y_m / 1e4, kMaxFieldArea_m2 / 1e4);
    throw ScenarioError("scenario", "reference", text);
  }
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
  o.soils = soilTableFrom(sc);
  return o;
}

TractorOptions tractorOptionsFrom(const ScenarioReader& sc) {
  TractorOptions o;
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.mass_kg = sc.getDouble("vehicle.mass_kg");
  o.driveline.four_wheel_drive = sc.getBool("vehicle.four_wheel_drive");
  o.driveline.ideal_speed_loop = sc.getBool("vehicle.ideal_speed_loop");
  o.implement.enabled = sc.getBool("implement.enabled");
  o.implement.draft_n = sc.getDouble("implement.draft_n");
  o.implement.reference_speed_mps = sc.getDouble("reference.speed_mps");
  o.steering.gain = sc.getDouble("steering.gain");
  o.steering.lag_s = sc.getDouble("steering.lag_s");
  o.steering.stop_rad = sc.getRadians("steering.stop_deg");
  o.actuation_period_s = sc.getDouble("actuation.period_s");
  o.antenna_offset_m = sc.getDouble("sensors.gps.antenna_offset_m");
  o.antenna_height_m = sc.getDouble("sensors.gps.antenna_height_m");
  sensorsFrom(sc, o.sensors);
  o.imu.p_RA_mount_B_m =
      Eigen::Vector3d(sc.getDouble("sensors.imu.mount_x_m"), sc.getDouble("sensors.imu.mount_y_m"),
                      sc.getDouble("sensors.imu.mount_z_m"));
  o.imu.gyro.noise_density = sc.getDouble("sensors.gyro.noise_density");
  o.imu.gyro.bias_walk = sc.getDouble("sensors.gyro.bias_walk");
  o.imu.gyro.fault = sensorFaultFrom(sc, "gyro", "bias_radps");
  o.imu.accel.noise_density = sc.getDouble("sensors.accel.noise_density");
  o.imu.accel.bias_walk = sc.getDouble("sensors.accel.bias_walk");
  o.imu.accel.fault = sensorFaultFrom(sc, "accel", "bias_mps2");
  GpsErrorOptions& g = o.sensors.gps;
  g.tail_probability = sc.getDouble("sensors.gps.tail_probability");
  g.tail_scale = sc.getDouble("sensors.gps.tail_scale");
  g.multipath_sigma_m = sc.getDouble("sensors.gps.multipath_sigma_m");
  g.multipath_tau_s = sc.getDouble("sensors.gps.multipath_tau_s");
  g.float_rate_per_s = sc.getDouble("sensors.gps.float_rate_per_s");
  g.float_duration_mean_s = sc.getDouble("sensors.gps.float_duration_s");
  g.float_sigma_m = sc.getDouble("sensors.gps.float_sigma_m");
  g.dropout_rate_per_s = sc.getDouble("sensors.gps.dropout_rate_per_s");
  g.dropout_duration_mean_s = sc.getDouble("sensors.gps.dropout_mean_s");
  return o;
}

}  // namespace ft
