#include "render/run_data.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "engine/file_io.h"
#include "render/run_track.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kPaperSteerLimit_rad = 35.0 * M_PI / 180.0;  // the paper's ±35° and ±35°/s

// The number at a dotted path, or `fallback` when any part of the path is absent or null.
double numberAt(const Json& j, const std::vector<std::string>& path, double fallback,
                const std::string& file) {
  const Json* node = &j;
  std::string name;
  for (const std::string& key : path) {
    name += (name.empty() ? "" : ".") + key;
    if (!node->is_object() || !node->contains(key) || (*node)[key].is_null()) return fallback;
    node = &(*node)[key];
  }
  if (!node->is_number()) {
    throw std::runtime_error(file + ": expected a number at '" + name + "', found " + node->dump());
  }
  return node->get<double>();
}

/// What a figure would otherwise draw as silent nonsense: a record cut short at a line end (fewer
/// rows than summary.json counts), times that stand still or run back, positions that are not
/// finite or lie beyond any field. A replay's directory (summary.json with a `replay` section) has
/// no truth: its true_* columns are nan by design and are not checked.
void checkSamples(const CsvTable& samples, const Json& summary, const std::string& summary_path) {
  samples.increasingNumbers("t_s");
  const bool replay = summary.contains("replay");
  for (const char* c : {"ref_x_m", "ref_y_m", "true_x_m", "true_y_m", "est_x_m", "est_y_m"}) {
    if (replay && std::string(c).rfind("true_", 0) == 0) continue;
    if (samples.has(c)) samples.boundedNumbers(c, kRecordCoordinateLimit_m);
  }
  if (summary.contains("samples") && summary["samples"].is_number_integer()) {
    const auto expected = summary["samples"].get<long long>();
    if (expected != static_cast<long long>(samples.rows())) {
      throw std::runtime_error(samples.source() + ": expected " + std::to_string(expected) +
                               " samples as " + summary_path + " records, found " +
                               std::to_string(samples.rows()) + " (a cut or altered file)");
    }
  }
}

std::string stringAt(const Json& j, const std::string& key) {
  return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

}  // namespace

RunData loadRunData(const std::string& run_dir) {
  const fs::path dir(run_dir);
  const std::string summary_path = (dir / "summary.json").string();
  if (!fs::exists(summary_path)) {
    throw std::runtime_error(summary_path +
                             ": cannot open the file (a run directory without summary.json is "
                             "incomplete)");
  }
  const Json j = readJsonFile(summary_path);
  if (!j.is_object()) throw std::runtime_error(summary_path + ": expected a JSON object");

  RunData r;
  r.dir = run_dir;
  r.samples = CsvTable::read((dir / "samples.csv").string());
  checkSamples(r.samples, j, summary_path);
  if (fs::exists(dir / "timing.csv")) r.timing = CsvTable::read((dir / "timing.csv").string());

  constexpr double kDegToRad = M_PI / 180.0;
  r.steer_angle_max_rad = numberAt(j, {"scenario", "nmpc", "steer_angle_max_deg"},
                                   kPaperSteerLimit_rad / kDegToRad, summary_path) *
                          kDegToRad;
  r.steer_rate_max_radps = numberAt(j, {"scenario", "nmpc", "steer_rate_max_degps"},
                                    kPaperSteerLimit_rad / kDegToRad, summary_path) *
                           kDegToRad;
  r.scoring_start_s = numberAt(j, {"tracking", "scoring_start_s"},
                               std::numeric_limits<double>::quiet_NaN(), summary_path);
  r.version = stringAt(j, "fieldtrack_version");
  r.estimator = stringAt(j, "estimator");
  r.controller = stringAt(j, "controller");
  r.plant = stringAt(j, "plant");
  r.seed = static_cast<long long>(numberAt(j, {"seed"}, 0.0, summary_path));

  if (j.contains("timing_us") && j["timing_us"].is_object()) {
    for (const auto& [name, stats] : j["timing_us"].items()) {
      PhaseTiming p;
      p.name = name;
      const std::string at = "timing_us." + name;
      for (const char* key : {"mean", "p50", "p99", "max"}) {
        if (!stats.is_object() || !stats.contains(key) || !stats[key].is_number()) {
          throw std::runtime_error(summary_path + ": expected a number at '" + at + "." + key +
                                   "'");
        }
      }
      p.mean_us = stats["mean"].get<double>();
      p.p50_us = stats["p50"].get<double>();
      p.p99_us = stats["p99"].get<double>();
      p.max_us = stats["max"].get<double>();
      r.phases.push_back(p);
    }
  }
  return r;
}

}  // namespace ft
