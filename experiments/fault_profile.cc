#include "experiments/fault_profile.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "engine/random.h"

namespace ft {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The shortest text that reads back exactly, as scenario.yaml writes doubles.
std::string text(double v) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

const char* const kActuationSensors[] = {"steer_angle", "wheel_speed", "steer_rate"};

}  // namespace

const std::vector<std::string>& faultProfiles() {
  static const std::vector<std::string> p = {"none", "random"};
  return p;
}

std::vector<std::pair<std::string, std::string>> drawFaultProfile(const std::string& profile,
                                                                  std::uint64_t run_seed,
                                                                  const std::string& controller) {
  std::vector<std::pair<std::string, std::string>> out;
  if (profile == "none") return out;
  if (profile != "random") {
    throw ScenarioError("--faults", "",
                        "unknown fault profile '" + profile + "'; expected none or random");
  }
  RandomStream rng(run_seed, "batch.faults");
  constexpr int kKinds = 10;
  // Every kind draws its inclusion and its parameters every time, so one kind's draws never
  // depend on another's.
  bool include[kKinds];
  bool any = false;
  for (int kind = 0; kind < kKinds; ++kind) {
    // A cap below the ~16 iterations of the cold-started first QP stops the run at its start,
    // so the cap is drawn less often than the rest.
    include[kind] = rng.uniform() < (kind == 8 ? 0.15 : 0.35);
    any = any || include[kind];
  }
  if (!any) include[static_cast<int>(rng.uniform() * kKinds) % kKinds] = true;
  auto set = [&](const std::string& key, double v) { out.emplace_back(key, text(v)); };
  auto start = [&]() { return std::floor(rng.uniform(20.0, 120.0) * 5.0) / 5.0; };
  auto pick = [&](int n) { return static_cast<int>(rng.uniform() * n) % n; };
  for (int kind = 0; kind < kKinds; ++kind) {
    const double t0 = start();
    const double u = rng.uniform(), v = rng.uniform(), w = rng.uniform();
    const int which = pick(4);
    if (!include[kind]) continue;
    const std::string sensor = which < 3 ? kActuationSensors[which] : "gps";
    switch (kind) {
      case 0:
        set("sensors.gps.dropout_start_s", t0);
        set("sensors.gps.dropout_duration_s", 1.0 + 29.0 * u);
        break;
      case 1:
        set("sensors.gps.float_start_s", t0);
        set("sensors.gps.float_episode_s", 2.0 + 18.0 * u);
        set("sensors.gps.float_bias_x_m", v - 0.5);
        set("sensors.gps.float_bias_y_m", w - 0.5);
        break;
      case 2: {
        const double r = 0.5 + 4.5 * v, a = 2.0 * M_PI * w;
        set("sensors.gps.jump_start_s", t0);
        set("sensors.gps.jump_duration_s", 0.2 + 4.8 * u);
        set("sensors.gps.jump_x_m", r * std::cos(a));
        set("sensors.gps.jump_y_m", r * std::sin(a));
        break;
      }
      case 3:
        set("sensors." + sensor + ".nonfinite_start_s", t0);
        set("sensors." + sensor + ".nonfinite_duration_s", 0.2 + 4.8 * u);
        if (sensor != "gps")
          out.emplace_back("sensors." + sensor + ".nonfinite_inf", v < 0.5 ? "true" : "false");
        break;
      case 4:
        set("sensors." + sensor + ".stale_start_s", t0);
        set("sensors." + sensor + ".stale_duration_s", 0.4 + 4.6 * u);
        break;
      case 5: {
        const std::string s = kActuationSensors[which % 3];
        set("sensors." + s + ".stuck_start_s", t0);
        set("sensors." + s + ".stuck_duration_s", 1.0 + 19.0 * u);
        break;
      }
      case 6:
        if (v < 0.5) {
          set("sensors.steer_angle.bias_rad", (2.0 * u - 1.0) * 3.0 * M_PI / 180.0);
        } else {
          set("sensors.wheel_speed.bias_mps", (2.0 * u - 1.0) * 0.3);
        }
        break;
      case 7:
        out.emplace_back("actuation.fault.mode", v < 0.5 ? "freeze" : "saturate");
        set("actuation.fault.start_s", t0);
        set("actuation.fault.duration_s", 0.5 + 9.5 * u);
        break;
      case 8:
        if (controller == "nmpc")
          out.emplace_back("nmpc.max_qp_iterations", std::to_string(2 + pick(29)));
        break;
      case 9:
        set("start.lateral_offset_m", (2.0 * u - 1.0) * 10.0);
        set("start.heading_error_deg", (2.0 * v - 1.0) * 90.0);
        break;
    }
  }
  // The reference restart draws from a stream of its own, so that the kinds above draw as they
  // did before it existed. It is drawn less often than most: a jump back to the start stops the
  // run (the divergence check), which leaves the run's other faults without a recovery to measure.
  RandomStream restart(run_seed, "batch.faults.reference_restart");
  const bool restarts = restart.uniform() < 0.15;
  const double t_restart = std::floor(restart.uniform(20.0, 120.0) * 5.0) / 5.0;
  if (restarts) set("reference.restart_s", t_restart);
  return out;
}

std::vector<FaultWindow> faultWindows(const ScenarioReader& sc) {
  std::vector<FaultWindow> out;
  auto window = [&](const std::string& name, const std::string& start_key,
                    const std::string& duration_key) {
    const double s = sc.getDouble(start_key), d = sc.getDouble(duration_key);
    if (s >= 0.0 && d > 0.0) out.push_back({name, s, s + d});
  };
  window("gps_dropout", "sensors.gps.dropout_start_s", "sensors.gps.dropout_duration_s");
  window("gps_float", "sensors.gps.float_start_s", "sensors.gps.float_episode_s");
  window("gps_jump", "sensors.gps.jump_start_s", "sensors.gps.jump_duration_s");
  window("gps_stale", "sensors.gps.stale_start_s", "sensors.gps.stale_duration_s");
  window("gps_nonfinite", "sensors.gps.nonfinite_start_s", "sensors.gps.nonfinite_duration_s");
  for (const char* s : kActuationSensors) {
    const std::string p = std::string("sensors.") + s + ".";
    window(std::string(s) + "_stuck", p + "stuck_start_s", p + "stuck_duration_s");
    window(std::string(s) + "_stale", p + "stale_start_s", p + "stale_duration_s");
    window(std::string(s) + "_nonfinite", p + "nonfinite_start_s", p + "nonfinite_duration_s");
  }
  if (sc.getString("actuation.fault.mode") != "none")
    window("actuator_" + sc.getString("actuation.fault.mode"), "actuation.fault.start_s",
           "actuation.fault.duration_s");
  // A restart is an instant: its window begins and ends at it.
  const double restart_s = sc.getDouble("reference.restart_s");
  if (restart_s >= 0.0) out.push_back({"reference_restart", restart_s, restart_s});
  // A calibration error is no window: the loop is to track despite it, and the recovery after a
  // window is measured with it in place. A QP iteration cap lasts the whole run.
  if (sc.getInt("nmpc.max_qp_iterations") < 31) out.push_back({"qp_iteration_cap", 0.0, kInf});
  return out;
}

}  // namespace ft
