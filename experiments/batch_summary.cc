#include "experiments/batch_summary.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engine/csv_reader.h"
#include "engine/file_io.h"
#include "engine/random.h"
#include "experiments/metrics.h"
#include "experiments/run.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Better = HeadlineMetric::Better;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csvNumber(double v) { return std::isfinite(v) ? formatDoubleExact(v) : ""; }

/// The ok runs' values of metric `m` for alternative `alt`, in run order, nulls left out.
std::vector<double> valuesOf(const std::vector<RunRecord>& records, int alt, std::size_t m) {
  std::vector<double> v;
  for (const RunRecord& r : records) {
    if (r.alternative == alt && r.status == RunStatus::kOk && std::isfinite(r.metrics[m])) {
      v.push_back(r.metrics[m]);
    }
  }
  return v;
}

Json intervalJson(const Interval& i) { return Json::array({number(i.lo), number(i.hi)}); }

std::uint64_t streamSeed(const BatchPlan& plan, const std::string& what) {
  return deriveSeed(plan.batchSeed(), "batch.bootstrap." + what);
}

Json distributionJson(const BatchPlan& plan, const std::string& label, const char* metric,
                      std::vector<double> v, const BootstrapOptions& bootstrap) {
  Json j;
  j["n"] = v.size();
  const std::string what = label + "." + metric;
  const Interval mean_ci =
      bootstrapInterval(v, Statistic::kMean, streamSeed(plan, what + ".mean"), bootstrap);
  const Interval median_ci =
      bootstrapInterval(v, Statistic::kMedian, streamSeed(plan, what + ".median"), bootstrap);
  j["mean"] = number(statistic(v, Statistic::kMean));
  j["median"] = number(statistic(v, Statistic::kMedian));
  std::sort(v.begin(), v.end());
  j["p95"] = number(quantileSorted(v, 0.95));
  j["max"] = number(v.empty() ? kNaN : v.back());
  j["mean_ci95"] = intervalJson(mean_ci);
  j["median_ci95"] = intervalJson(median_ci);
  return j;
}

/// The paired differences a - b of metric `m` over the seeds where both alternatives are ok.
Json pairedJson(const BatchPlan& plan, const std::vector<RunRecord>& records, int a, int b,
                std::size_t m, const BootstrapOptions& bootstrap) {
  const HeadlineMetric& metric = headlineMetrics()[m];
  std::vector<double> va(plan.seeds(), kNaN), vb(plan.seeds(), kNaN);
  for (const RunRecord& r : records) {
    if (r.status != RunStatus::kOk) continue;
    if (r.alternative == a) va[r.seed_index] = r.metrics[m];
    if (r.alternative == b) vb[r.seed_index] = r.metrics[m];
  }
  std::vector<double> d;
  int a_better = 0, b_better = 0, ties = 0;
  for (int s = 0; s < plan.seeds(); ++s) {
    if (!std::isfinite(va[s]) || !std::isfinite(vb[s])) continue;
    d.push_back(va[s] - vb[s]);
    if (va[s] == vb[s]) {
      ++ties;
    } else if ((va[s] < vb[s]) == (metric.better == Better::kLower)) {
      ++a_better;
    } else {
      ++b_better;
    }
  }
  const std::string what = "paired." + plan.alternatives()[a].label + "." +
                           plan.alternatives()[b].label + "." + metric.name;
  Json j;
  j["pairs"] = d.size();
  j["median_difference"] = number(statistic(d, Statistic::kMedian));
  j["median_difference_ci95"] = intervalJson(
      bootstrapInterval(d, Statistic::kMedian, streamSeed(plan, what + ".median"), bootstrap));
  if (metric.better != Better::kNeither) {
    j["a_better"] = a_better;
    j["b_better"] = b_better;
    j["ties"] = ties;
  }
  return j;
}

}  // namespace

const std::vector<HeadlineMetric>& headlineMetrics() {
  static const std::vector<HeadlineMetric> metrics = {
      {"time_error_true_all_mean_m", "/tracking/time_error_true_m/all/mean", Better::kLower},
      {"time_error_true_strips_mean_m", "/tracking/time_error_true_m/strips/mean", Better::kLower},
      {"time_error_true_strips_p95_m", "/tracking/time_error_true_m/strips/p95", Better::kLower},
      {"time_error_true_headlands_mean_m", "/tracking/time_error_true_m/headlands/mean",
       Better::kLower},
      {"time_error_true_headlands_p95_m", "/tracking/time_error_true_m/headlands/p95",
       Better::kLower},
      {"time_error_true_all_max_m", "/tracking/time_error_true_m/all/max", Better::kLower},
      {"time_error_est_all_mean_m", "/tracking/time_error_est_m/all/mean", Better::kLower},
      {"cross_track_true_all_mean_m", "/tracking/cross_track_true_m/all/mean", Better::kLower},
      {"cross_track_true_all_p95_m", "/tracking/cross_track_true_m/all/p95", Better::kLower},
      {"kappa_rmse", "/estimation/kappa_rmse", Better::kLower},
      {"mu_rmse_turns", "/estimation/mu_rmse_turns", Better::kLower},
      {"truth_kappa_mean", "/truth/kappa_mean", Better::kNeither},
      {"realtime_factor", "/realtime_factor", Better::kHigher},
  };
  return metrics;
}

const char* runStatusName(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kMissing:
      return "missing";
  }
  return "unknown";
}

std::string batchRunDir(const std::string& batch_dir, int run) {
  return (fs::path(batch_dir) / "runs" / std::to_string(run)).string();
}

RunRecord readRunRecord(const BatchPlan& plan, const std::string& batch_dir, int run) {
  RunRecord r;
  r.index = run;
  r.seed_index = plan.seedIndexOf(run);
  r.alternative = plan.alternativeOf(run);
  r.seed = plan.seedOf(r.seed_index);
  r.varied_values = plan.variedValues(run);
  r.metrics.assign(headlineMetrics().size(), kNaN);
  const fs::path dir = batchRunDir(batch_dir, run);
  if (fs::exists(dir / "summary.json")) {
    r.status = RunStatus::kOk;
    const Json j = readJsonFile(dir / "summary.json");
    for (std::size_t m = 0; m < headlineMetrics().size(); ++m) {
      const Json::json_pointer p(headlineMetrics()[m].summary_pointer);
      if (j.contains(p) && j.at(p).is_number()) r.metrics[m] = j.at(p).get<double>();
    }
  } else if (fs::exists(dir / "failure.json")) {
    r.status = RunStatus::kFailed;
    const Json j = readJsonFile(dir / "failure.json");
    const auto reason = j.is_object() ? j.find("reason") : j.end();
    // An empty reason says no more than a missing one (found by the failure_json fuzz target).
    const bool given =
        reason != j.end() && reason->is_string() && !reason->get_ref<const std::string&>().empty();
    r.failure = given ? reason->get<std::string>() : "(failure.json gives no reason)";
  }
  return r;
}

std::string batchCsv(const BatchPlan& plan, const std::vector<RunRecord>& records) {
  std::string csv = "index,seed_index,seed,alternative";
  for (const std::string& key : plan.variedKeys()) csv += "," + csvField(key);
  csv += ",status,failure";
  for (const HeadlineMetric& m : headlineMetrics()) csv += std::string(",") + m.name;
  csv += "\n";
  for (const RunRecord& r : records) {
    csv += std::to_string(r.index) + "," + std::to_string(r.seed_index) + "," +
           std::to_string(r.seed) + "," + csvField(plan.alternatives()[r.alternative].label);
    for (const std::string& v : r.varied_values) csv += "," + csvField(v);
    csv += std::string(",") + runStatusName(r.status) + "," + csvField(r.failure);
    for (double v : r.metrics) csv += "," + csvNumber(v);
    csv += "\n";
  }
  return csv;
}

Json batchSummaryJson(const BatchPlan& plan, const std::vector<RunRecord>& records,
                      const BootstrapOptions& bootstrap) {
  const auto count = [&](int alt, RunStatus s) {
    return std::count_if(records.begin(), records.end(), [&](const RunRecord& r) {
      return (alt < 0 || r.alternative == alt) && r.status == s;
    });
  };
  const int n_alt = static_cast<int>(plan.alternatives().size());
  Json j;
  j["schema_version"] = 1;
  j["fieldtrack_version"] = versionString();
  j["complete"] = count(-1, RunStatus::kMissing) == 0 && count(-1, RunStatus::kFailed) == 0;
  j["runs"] = {{"total", records.size()},
               {"ok", count(-1, RunStatus::kOk)},
               {"failed", count(-1, RunStatus::kFailed)},
               {"missing", count(-1, RunStatus::kMissing)}};
  j["seeds"] = plan.seeds();
  j["batch_seed"] = plan.batchSeed();
  Json vary = Json::array();
  for (const VarySpec& s : plan.specs()) vary.push_back(s.text);
  j["vary"] = vary;
  j["bootstrap"] = {{"method", "percentile"},
                    {"resamples", bootstrap.resamples},
                    {"confidence", bootstrap.confidence}};

  Json alternatives = Json::array();
  for (int a = 0; a < n_alt; ++a) {
    const Alternative& alt = plan.alternatives()[a];
    Json ja;
    ja["label"] = alt.label;
    Json settings = Json::object();
    for (const auto& [key, value] : alt.settings) settings[key] = value;
    ja["settings"] = settings;
    ja["runs"] = plan.seeds();
    ja["ok"] = count(a, RunStatus::kOk);
    ja["failed"] = count(a, RunStatus::kFailed);
    Json metrics = Json::object();
    for (std::size_t m = 0; m < headlineMetrics().size(); ++m) {
      const char* name = headlineMetrics()[m].name;
      metrics[name] = distributionJson(plan, alt.label, name, valuesOf(records, a, m), bootstrap);
    }
    ja["metrics"] = metrics;
    alternatives.push_back(ja);
  }
  j["alternatives"] = alternatives;

  Json paired = Json::array();
  const bool pairs = n_alt <= kMaxPairedAlternatives;
  for (int a = 0; pairs && a < n_alt; ++a) {
    for (int b = a + 1; b < n_alt; ++b) {
      Json jp;
      jp["a"] = plan.alternatives()[a].label;
      jp["b"] = plan.alternatives()[b].label;
      Json metrics = Json::object();
      for (std::size_t m = 0; m < headlineMetrics().size(); ++m) {
        metrics[headlineMetrics()[m].name] = pairedJson(plan, records, a, b, m, bootstrap);
      }
      jp["metrics"] = metrics;
      paired.push_back(jp);
    }
  }
  j["paired"] = paired;
  if (!pairs) {
    j["paired_omitted"] = std::to_string(n_alt) + " alternatives: pairs are compared for at most " +
                          std::to_string(kMaxPairedAlternatives);
  }

  Json failed = Json::array(), missing = Json::array();
  for (const RunRecord& r : records) {
    if (r.status == RunStatus::kFailed) {
      failed.push_back({{"index", r.index},
                        {"seed", r.seed},
                        {"alternative", plan.alternatives()[r.alternative].label},
                        {"failure", r.failure}});
    } else if (r.status == RunStatus::kMissing) {
      missing.push_back(r.index);
    }
  }
  j["failed_runs"] = failed;
  j["missing_runs"] = missing;
  return j;
}

std::string errorSamplesCsv(const BatchPlan& plan, const std::vector<RunRecord>& records,
                            const std::string& batch_dir) {
  static const char* const kColumns[] = {"segment", "time_error_true_m", "time_error_est_m",
                                         "cross_track_true_m"};
  std::string csv =
      "alternative,index,seed_index,segment,time_error_true_m,time_error_est_m,"
      "cross_track_true_m\n";
  for (const RunRecord& r : records) {
    if (r.status != RunStatus::kOk) continue;
    const std::string path = (fs::path(batchRunDir(batch_dir, r.index)) / "samples.csv").string();
    const CsvLines samples = readCsvFile(path);
    if (!samples.has_header) throw std::runtime_error("cannot read " + path + ": no header row");
    const std::vector<std::string>& header = samples.header.fields;
    std::vector<std::size_t> at;
    for (const char* c : kColumns) {
      const auto it = std::find(header.begin(), header.end(), c);
      if (it == header.end()) {
        throw std::runtime_error(path + ": no column '" + c + "' in the header");
      }
      at.push_back(static_cast<std::size_t>(it - header.begin()));
    }
    const std::string prefix = csvField(plan.alternatives()[r.alternative].label) + "," +
                               std::to_string(r.index) + "," + std::to_string(r.seed_index);
    for (const CsvRecord& row : samples.rows) {
      const std::vector<std::string>& cells = row.fields;
      if (cells.size() != header.size()) {
        throw std::runtime_error(samples.where(row.line) + "a row with " +
                                 std::to_string(cells.size()) + " cells, expected " +
                                 std::to_string(header.size()));
      }
      const std::string& segment = cells[at[0]];
      if (segment != "strip" && segment != "headland") continue;
      csv += prefix;
      for (std::size_t c : at) csv += "," + cells[c];
      csv += "\n";
    }
  }
  return csv;
}

}  // namespace ft
