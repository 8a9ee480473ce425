#pragma once
// What a batch reports over its runs (docs/design.md, sections 9 and 10): batch.csv, one row per
// run; batch_summary.json, the distribution of every headline metric per alternative with seeded
// bootstrap confidence intervals, and the paired differences between alternatives on the same
// seeds; batch_error_samples.csv, every scored sample of every completed run, behind the error
// CDF figure. All three are functions of the run directories alone and hold no paths; the one
// wall-clock quantity is `realtime_factor`. So shards merged on a cluster give the same files as
// one local batch, `realtime_factor` aside.
//
// Batch directory layout: DIR/runs/<index>/ (a run directory; `failure.json` beside the run's
// files when it failed), DIR/batch_manifest.json, DIR/shards/<I>-of-<N>.json, and the outputs.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "experiments/batch_plan.h"
#include "experiments/bootstrap.h"

namespace ft {

/// A headline metric of a run: its column in batch.csv and key in batch_summary.json, where
/// summary.json holds it, and which way is better.
struct HeadlineMetric {
  enum class Better { kLower, kHigher, kNeither };
  const char* name;
  const char* summary_pointer;  ///< JSON pointer into summary.json
  Better better;                ///< kNeither: a condition of the run (e.g. the true slip)
};

/// The headline metrics, in column order.
const std::vector<HeadlineMetric>& headlineMetrics();

enum class RunStatus { kOk, kFailed, kMissing };
const char* runStatusName(RunStatus s);

/// One run as the batch directory records it.
struct RunRecord {
  int index = 0;
  int seed_index = 0;
  int alternative = 0;
  long long seed = 0;
  std::vector<std::string> varied_values;  ///< one per BatchPlan::variedKeys()
  RunStatus status = RunStatus::kMissing;
  std::string failure;          ///< why it failed: "exit status 2: ...", "signal 11 (SIGSEGV)"
  std::vector<double> metrics;  ///< one per headlineMetrics() entry; NaN where null or not ok
};

/// DIR/runs/<run>.
std::string batchRunDir(const std::string& batch_dir, int run);

/// Reads run `run` of `plan` from its run directory: ok where summary.json exists, failed where
/// failure.json does, else missing.
RunRecord readRunRecord(const BatchPlan& plan, const std::string& batch_dir, int run);

/// batch.csv: index, seed_index, seed, alternative, the varied keys, status, failure, the headline
/// metrics. Numbers are written exactly (formatDoubleExact); a null metric is an empty cell.
std::string batchCsv(const BatchPlan& plan, const std::vector<RunRecord>& records);

/// Most alternatives whose every pair batch_summary.json compares: the pairs grow as A^2 / 2 and
/// each costs a bootstrap over the seeds, so 215 alternatives (23,005 pairs) would take the
/// summary hours; above it `paired` is empty and `paired_omitted` says why.
inline constexpr int kMaxPairedAlternatives = 20;

/// batch_summary.json:
///   complete (every run ok: none missing, none failed), runs {total, ok, failed, missing}, seeds,
///   batch_seed, vary,
///   bootstrap {method, resamples, confidence},
///   alternatives[]: {label, settings, runs, ok, failed, metrics {NAME: {n, mean, median, p95,
///     max, mean_ci95 [lo, hi], median_ci95 [lo, hi]}}} over the ok runs where NAME is not null,
///   paired[] (empty, and paired_omitted a sentence, above kMaxPairedAlternatives alternatives):
///     for every two alternatives a, b: {a, b, metrics {NAME: {pairs, median_difference
///     (a - b), median_difference_ci95, a_better, b_better, ties}}} over the seeds where both are
///     ok and not null (conditions have no better side: no counts),
///   failed_runs[] {index, seed, alternative, failure}, missing_runs[] (indices).
/// Every bootstrap stream is seeded from the batch seed and what it resamples.
nlohmann::ordered_json batchSummaryJson(const BatchPlan& plan,
                                        const std::vector<RunRecord>& records,
                                        const BootstrapOptions& bootstrap = {});

/// batch_error_samples.csv: alternative, index, seed_index, segment, time_error_true_m,
/// time_error_est_m, cross_track_true_m for every scored sample (strip or headland) of every
/// completed run, copied from its samples.csv.
std::string errorSamplesCsv(const BatchPlan& plan, const std::vector<RunRecord>& records,
                            const std::string& batch_dir);

}  // namespace ft
