#include "experiments/fault_campaign.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "engine/csv_reader.h"
#include "engine/file_io.h"
#include "experiments/metrics.h"

namespace ft {
namespace {

using Json = nlohmann::ordered_json;

/// Columns of samples.csv that may hold nan by their schema: the true mu where it is undefined,
/// and the sensor readings, which a fault may make non-finite.
bool mayBeNonfinite(const std::string& column) {
  return column == "true_mu" || column.rfind("meas_", 0) == 0;
}

/// Non-finite fields of a run's samples.csv outside those columns (-1: unreadable).
long nonfiniteFields(const std::string& path) {
  try {
    const CsvLines csv = readCsvFile(path);
    if (!csv.has_header) return -1;
    const std::vector<std::string>& header = csv.header.fields;
    long n = 0;
    for (const CsvRecord& row : csv.rows) {
      for (std::size_t c = 0; c < row.fields.size() && c < header.size(); ++c) {
        if (mayBeNonfinite(header[c])) continue;
        double v = 0.0;
        if (parseCsvNumber(row.fields[c], v) && !std::isfinite(v)) ++n;
      }
    }
    return n;
  } catch (const CsvError&) {
    return -1;
  }
}

}  // namespace

Json faultCampaignJson(const BatchPlan& plan, const std::vector<RunRecord>& records,
                       const std::string& batch_dir) {
  namespace fs = std::filesystem;
  int crashed = 0, nonfinite_runs = 0, stops = 0, explained = 0;
  long nonfinite_values = 0;
  std::map<std::string, int> reasons, statuses;
  std::vector<double> recovery_s;
  int within = 0;
  for (const RunRecord& r : records) {
    if (r.status == RunStatus::kFailed) ++crashed;
    if (r.status != RunStatus::kOk) continue;
    const fs::path run = batchRunDir(batch_dir, r.index);
    const long n = nonfiniteFields((run / "samples.csv").string());
    if (n != 0) ++nonfinite_runs;
    nonfinite_values += std::max(n, 0L);
    const Json s = readJsonFile((run / "summary.json").string());
    const Json health = s.value("health", Json::object());
    for (const Json& e : health.value("safe_stops", Json::array())) {
      ++stops;
      const std::string reason = e.value("reason", std::string("none"));
      ++reasons[reason];
      if (reason != "none" && !e.value("detail", std::string()).empty()) ++explained;
    }
    const Json rec = health.value("recovery", Json::object());
    const std::string status = rec.value("status", std::string("missing"));
    ++statuses[status];
    if (rec.contains("time_s") && rec["time_s"].is_number()) {
      recovery_s.push_back(rec["time_s"].get<double>());
      if (status == "recovered") ++within;
    }
  }
  std::sort(recovery_s.begin(), recovery_s.end());
  auto q = [&](double p) {
    const double v = quantileSorted(recovery_s, p);
    return std::isfinite(v) ? Json(v) : Json(nullptr);
  };
  Json recovery = Json::object();
  for (const auto& [k, v] : statuses) recovery[k] = v;
  recovery["measured"] = recovery_s.size();
  recovery["within_window"] = within;
  recovery["p50_s"] = q(0.5);
  recovery["p95_s"] = q(0.95);
  recovery["max_s"] = recovery_s.empty() ? Json(nullptr) : Json(recovery_s.back());
  Json reason_counts = Json::object();
  for (const auto& [k, v] : reasons) reason_counts[k] = v;
  Json j;
  j["profile"] = plan.faults();
  j["runs"] = records.size();
  j["crashed"] = crashed;
  j["nonfinite_runs"] = nonfinite_runs;
  j["nonfinite_values"] = nonfinite_values;
  j["safe_stops"] = stops;
  j["safe_stops_explained"] = explained;
  j["safe_stop_reasons"] = reason_counts;
  j["recovery"] = recovery;
  j["contract_met"] = crashed == 0 && nonfinite_runs == 0 && explained == stops;
  return j;
}

}  // namespace ft
