#pragma once
// The loop's contract under faults, checked over a batch's runs (docs/design.md, section 10,
// "Fault campaigns"): no run crashed; no non-finite value in any output (samples.csv, beyond the
// columns its schema allows to be nan: true_mu, and the sensor readings a fault made non-finite);
// every safe stop names its reason and what tripped it; and, per run whose last fault window
// ended and that did not stop, the time until the true error was back below
// health.recovery_error_m (summary.json health.recovery), with its distribution.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "experiments/batch_plan.h"
#include "experiments/batch_summary.h"

namespace ft {

/// batch_summary.json's `faults` object:
///   profile, runs, crashed (failed runs), nonfinite_runs, nonfinite_values, safe_stops,
///   safe_stops_explained, safe_stop_reasons {reason: count}, recovery {status: count, measured,
///   within_window, p50_s, p95_s, max_s}, contract_met (0 crashed, 0 non-finite, every safe stop
///   explained).
nlohmann::ordered_json faultCampaignJson(const BatchPlan& plan,
                                         const std::vector<RunRecord>& records,
                                         const std::string& batch_dir);

}  // namespace ft
