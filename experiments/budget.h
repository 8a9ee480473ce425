#pragma once
// `fieldtrack budget` (docs/design.md, section 10): an error budget of one scenario from paired
// counterfactual runs. Each row removes one error source by a set of key overrides (bumps, each
// sensor's noise, the antenna's sway, GPS dropouts, the steering servo's lag, the wheel-speed
// loop's error, soil patches, estimation itself); the floor removes all of them together. Every
// row runs on the same seeds as the baseline, so a row's effect is a paired difference per seed:
//   d_s = e_s(baseline) - e_s(row),
// e_s the run's mean true time-based error on the strips (and apart on the headland turns). A row
// reports the median over seeds of e_s, the median of d_s with its seeded percentile-bootstrap
// interval (bootstrap.h), and the share median(d) / median(e(baseline)) of the baseline's error
// it explains. Shares of single rows need not add up to the floor's: the sources interact.
//
// A row whose source the scenario does not have (bumps on the kinematic plant, sensor noise with
// sensors.noise=false, estimation with estimator=truth) is not run and is reported as not
// applicable, with the reason.
//
// The runs are a batch (batch.h) of the baseline and the applicable rows as alternatives of one
// multi-key --vary into DIR: child processes, --jobs at a time, finished runs kept across a crash,
// a rerun of the same command resumes. DIR holds budget.json, budget.csv, budget.{png,svg,pdf}
// beside the batch's runs/ and batch_manifest.json.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/bootstrap.h"
#include "experiments/scenario.h"

namespace ft {

/// One counterfactual: the error source it removes and the key overrides that remove it.
struct BudgetRow {
  std::string name;     ///< "bumps", "gps_noise", ..., "all"
  std::string removes;  ///< one line: what the overrides remove
  std::vector<std::pair<std::string, std::string>> settings;  ///< key, value text
  bool applicable = true;
  std::string not_applicable;  ///< why not, where !applicable
};

/// The rows for `base` in the table's order, the floor ("all": every applicable row's settings)
/// last. Settings only name keys whose value they change.
std::vector<BudgetRow> budgetRows(const Scenario& base);

struct BudgetOptions {
  int seeds = 0;  ///< >= 1
  int jobs = 0;   ///< children at a time; 0 = the CPUs this process may use
  std::string out_dir;
  std::vector<std::string> plugins;  ///< plug-ins every run loads (absolute paths)
  BootstrapOptions bootstrap;
  /// Each run forked from this process and run by this function (BatchOptions::run_in_child);
  /// empty: each run execs the fieldtrack executable.
  std::function<int(const std::vector<std::string>& argv)> run_in_child;
};

/// One metric of one row over the seeds.
struct BudgetMetric {
  std::vector<double> per_seed_m;  ///< e_s by seed index; NaN where the run is not ok
  double median_m = 0.0;           ///< median of e_s over the ok runs
  int pairs = 0;                   ///< seeds where the row and the baseline are both ok
  double difference_m = 0.0;       ///< median of d_s (NaN for the baseline)
  Interval difference_ci95_m{0.0, 0.0};
  double share = 0.0;  ///< difference_m / the baseline's median_m
};

struct BudgetRowResult {
  BudgetRow row;
  int ok = 0, failed = 0, missing = 0;
  BudgetMetric strips, headlands;
};

/// The budget of the batch in `dir` (run by runBudget): the baseline first ("baseline", no
/// settings), then every row of budgetRows(base); rows not applicable carry no numbers.
std::vector<BudgetRowResult> budgetResults(const Scenario& base, int seeds, const std::string& dir,
                                           const BootstrapOptions& bootstrap = {});

/// budget.json: the resolved scenario, the seeds, the bootstrap, and every row with its
/// settings and numbers.
nlohmann::ordered_json budgetJson(const Scenario& base, int seeds,
                                  const std::vector<BudgetRowResult>& rows,
                                  const BootstrapOptions& bootstrap);
/// budget.csv: one line per row (columns in docs/outputs.md); empty cells where not applicable.
std::string budgetCsv(const std::vector<BudgetRowResult>& rows);
/// The table printed to the terminal.
std::string budgetTable(const std::vector<BudgetRowResult>& rows);

/// Runs (or resumes) the budget of `base` into options.out_dir and writes its outputs. Returns
/// the exit status: 0 when every run has ended (failed runs are reported), 128 + signal when
/// stopped. Bad options throw ScenarioError before any run starts.
int runBudget(const Scenario& base, const BudgetOptions& options);

}  // namespace ft
