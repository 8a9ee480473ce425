#include "experiments/tune.h"

#include <algorithm>
#include <cmath>

#include "controller/controller_registry.h"
#include "experiments/run.h"
#include "fieldtrack/version.h"

namespace ft {

std::vector<std::string> tunedKeys(const std::string& controller) {
  const ControllerComponent& c = controllerRegistry().get(controller, "controller");
  if (c.tunable_keys.empty()) {
    std::string tunable;
    for (const ControllerComponent& e : controllerRegistry().entries()) {
      if (!e.tunable_keys.empty()) tunable += (tunable.empty() ? "" : ", ") + e.name;
    }
    throw ScenarioError(
        "tune", "controller",
        "controller '" + controller + "' registers no gains to tune; these do: " + tunable);
  }
  return c.tunable_keys;
}

std::vector<std::string> tuneKeys(const std::string& controller,
                                  const std::vector<std::string>& requested) {
  if (requested.empty()) return tunedKeys(controller);
  for (const std::string& key : requested) {
    const KeySpec* spec = findScenarioKey(key);
    if (!spec) throw ScenarioError("tune --keys", key, "unknown key '" + key + "'");
    if (spec->type != KeyType::kDouble || !(spec->min >= 0.0)) {
      throw ScenarioError("tune --keys", key,
                          "'" + key +
                              "' is not a real-valued key with non-negative values; the search "
                              "scales each value by factors of 2^(+-1/2)");
    }
  }
  return requested;
}

double tuneObjective(const Scenario& sc, int seeds) {
  std::vector<double> v;
  for (int k = 0; k < seeds; ++k) {
    Scenario s = sc;
    s.set("seed", std::to_string(sc.getInt("seed") + k), "tune");
    v.push_back(runScenario(s).metrics.time_error_true.all.mean);
  }
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TuneResult tuneController(const Scenario& base, int seeds, int max_rounds,
                          const std::vector<std::string>& requested) {
  Scenario best = base;
  TuneResult r;
  const std::vector<std::string> keys = tuneKeys(base.getString("controller"), requested);
  for (const std::string& key : keys) {
    if (!(base.getDouble(key) > 0.0)) {
      throw ScenarioError("tune", key,
                          "'" + key + "' is " + base.text(key) +
                              ": a search that scales it cannot move it; start it above 0");
    }
  }
  double f_best = tuneObjective(best, seeds);
  r.initial_objective_m = f_best;
  ++r.evaluations;
  const double factors[] = {std::sqrt(2.0), 1.0 / std::sqrt(2.0)};
  for (int round = 0; round < max_rounds; ++round) {
    ++r.rounds;
    bool moved = false;
    for (const std::string& key : keys) {
      for (double f : factors) {
        const double v = best.getDouble(key) * f;
        const KeySpec* spec = findScenarioKey(key);
        if (v < spec->min || v > spec->max) continue;
        Scenario trial = best;
        trial.set(key, formatDoubleExact(v), "tune");
        const double obj = tuneObjective(trial, seeds);
        ++r.evaluations;
        if (obj < f_best) {
          r.moves.push_back(TuneMove{key, best.getDouble(key), v, f_best, obj});
          best = trial;
          f_best = obj;
          moved = true;
          break;
        }
      }
    }
    if (!moved) {
      r.converged = true;
      break;
    }
  }
  for (const std::string& key : keys) r.gains.emplace_back(key, best.getDouble(key));
  r.objective_m = f_best;
  return r;
}

nlohmann::json tuneJson(const Scenario& base, int seeds, int max_rounds, const TuneResult& r) {
  nlohmann::json j;
  j["fieldtrack_version"] = versionString();
  j["controller"] = base.getString("controller");
  j["seeds"] = seeds;
  j["first_seed"] = base.getInt("seed");
  j["max_rounds"] = max_rounds;
  j["rounds"] = r.rounds;
  j["converged"] = r.converged;
  j["evaluations"] = r.evaluations;
  j["initial_objective_m"] = r.initial_objective_m;
  j["objective_m"] = r.objective_m;
  nlohmann::json gains = nlohmann::json::object();
  for (const auto& [key, value] : r.gains) gains[key] = value;
  j["gains"] = gains;
  nlohmann::json moves = nlohmann::json::array();
  for (const TuneMove& m : r.moves) {
    moves.push_back({{"key", m.key},
                     {"from", m.from},
                     {"to", m.to},
                     {"objective_before_m", m.objective_before_m},
                     {"objective_after_m", m.objective_after_m}});
  }
  j["moves"] = moves;
  j["scenario"] = base.toJson();
  return j;
}

}  // namespace ft
