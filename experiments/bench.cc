#include "experiments/bench.h"

#include "experiments/run.h"
#include "fieldtrack/version.h"

namespace ft {
namespace {

nlohmann::ordered_json phaseJson(std::vector<double> v) {
  const PhaseStats s = phaseStats(std::move(v));
  return nlohmann::ordered_json{{"mean", s.mean}, {"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
}

}  // namespace

nlohmann::ordered_json benchPhases(const Scenario& base, int min_samples) {
  std::vector<double> est, est_prep, fb, prep, combined, whole;
  // The combined feedback split by the sample's GPS fix: an invalid fix changes the MHE's
  // arrival data, so its tail is read on its own (docs/design.md, "The benchmark").
  std::vector<double> combined_gps_valid, combined_gps_invalid;
  int runs = 0;
  bool est_phases = false, ctrl_phases = false;
  std::string estimator, controller;
  while (static_cast<int>(fb.size()) < min_samples) {
    Scenario sc = base;
    sc.set("seed", std::to_string(base.getInt("seed") + runs), "bench");
    const RunResult r = runScenario(sc);
    for (const SampleRecord& s : r.recorder.samples()) {
      const PhaseTimes& t = s.times;
      est.push_back(t.estimator_estimation_us);
      est_prep.push_back(t.estimator_preparation_us);
      fb.push_back(t.controller_feedback_us);
      prep.push_back(t.controller_preparation_us);
      const double c = t.estimator_estimation_us + t.controller_feedback_us;
      combined.push_back(c);
      (s.y.gps_valid ? combined_gps_valid : combined_gps_invalid).push_back(c);
      whole.push_back(c + t.estimator_preparation_us + t.controller_preparation_us);
    }
    est_phases = r.estimator_has_phases;
    ctrl_phases = r.controller_has_phases;
    estimator = r.estimator_name;
    controller = r.controller_name;
    ++runs;
  }
  nlohmann::ordered_json j;
  j["fieldtrack_version"] = versionString();
  j["build"] = kBuildFlavour;
  j["plant"] = base.getString("plant");
  j["estimator"] = estimator;
  j["controller"] = controller;
  j["runs"] = runs;
  j["samples"] = fb.size();
  nlohmann::ordered_json phases = nlohmann::ordered_json::object();
  if (est_phases) {
    phases["mhe_preparation"] = phaseJson(est_prep);
    phases["mhe_estimation"] = phaseJson(est);
  }
  if (ctrl_phases) {
    phases["nmpc_preparation"] = phaseJson(prep);
    phases["nmpc_feedback"] = phaseJson(fb);
  }
  if (est_phases && ctrl_phases) phases["combined_feedback"] = phaseJson(combined);
  phases["whole_step"] = phaseJson(whole);
  j["timing_us"] = phases;
  nlohmann::ordered_json by_gps;
  by_gps["valid_samples"] = combined_gps_valid.size();
  by_gps["invalid_samples"] = combined_gps_invalid.size();
  by_gps["valid"] = phaseJson(std::move(combined_gps_valid));
  by_gps["invalid"] = phaseJson(std::move(combined_gps_invalid));
  j["combined_feedback_by_gps_us"] = by_gps;
  return j;
}

}  // namespace ft
