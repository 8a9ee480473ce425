#include "experiments/report.h"
#include "experiments/run_directory.h"
#include "render/paper_table1.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace ft {
namespace {

std::string fmt(const char* f, double a, double b, double c, double d) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

std::string cell(double v) {
  if (!std::isfinite(v)) return "   n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%6.3f", v);
  return buf;
}

std::string timingTable(const nlohmann::ordered_json& timing) {
  std::string s =
      "Table 1, solver phases     ours mean / p50 / p99 / max [us]     paper avg / max [us]\n";
  for (const PaperPhase& p : kPaperPhases) {
    if (!timing.contains(p.name)) continue;
    const auto& t = timing[p.name];
    char buf[256];
    std::snprintf(buf, sizeof buf, "  %-22s %8.2f %8.2f %8.2f %8.2f      %8.0f %8.0f\n", p.label,
                  t["mean"].get<double>(), t["p50"].get<double>(), t["p99"].get<double>(),
                  t["max"].get<double>(), p.avg_ms * 1000, p.max_ms * 1000);
    s += buf;
  }
  return s;
}

}  // namespace

std::string runReport(const Scenario& sc, const RunResult& r) {
  const RunMetrics& m = r.metrics;
  std::string s;
  s += "fieldtrack run: stack " + sc.getString("stack") + ", plant " + sc.getString("plant") +
       ", estimator " + r.estimator_name + ", controller " + r.controller_name + ", soil " +
       sc.getString("soil") + ", seed " + sc.text("seed") + "\n";
  s += fmt("  %.1f s simulated in %.3f s wall (%.0fx real time), %.0f samples\n", r.duration_s,
           r.wall_s, r.realtime_factor, static_cast<double>(r.recorder.samples().size()));
  const nlohmann::ordered_json summary = summaryJson(sc, r);
  s += timingTable(summary["timing_us"]);
  s += "Tracking from " + sc.text("scoring.start_s") +
       " s [m]      mean (est / true)      max (est / true)     paper mean / max (est)\n";
  s += "  strips               " + cell(m.time_error_est.strips.mean) + " / " +
       cell(m.time_error_true.strips.mean) + "      " + cell(m.time_error_est.strips.max) + " / " +
       cell(m.time_error_true.strips.max) + "      0.26 / 0.68\n";
  s += "  headland turns       " + cell(m.time_error_est.headlands.mean) + " / " +
       cell(m.time_error_true.headlands.mean) + "      " + cell(m.time_error_est.headlands.max) +
       " / " + cell(m.time_error_true.headlands.max) + "      0.60 / 1.54\n";
  s += "  all                  " + cell(m.time_error_est.all.mean) + " / " +
       cell(m.time_error_true.all.mean) + "      " + cell(m.time_error_est.all.max) + " / " +
       cell(m.time_error_true.all.max) + "      0.39 / -\n";
  for (const std::string& n : m.notes) s += "  note: " + n + "\n";
  s += "health: " + r.health.verdict + "\n";
  return s;
}

std::string benchReport(const nlohmann::ordered_json& j) {
  std::string s = j["fieldtrack_version"].get<std::string>() + ", " +
                  std::to_string(j["samples"].get<std::size_t>()) + " closed-loop samples\n";
  s += timingTable(j["timing_us"]);
  // Not in the paper's table: the latency from the measurement to the command, and the whole
  // sample's solver time.
  const std::pair<const char*, const char*> extra[] = {
      {"combined_feedback", "combined feedback"}, {"whole_step", "whole step"}};
  for (const auto& [name, label] : extra) {
    if (!j["timing_us"].contains(name)) continue;
    const auto& t = j["timing_us"][name];
    char buf[256];
    std::snprintf(buf, sizeof buf, "  %-22s %8.2f %8.2f %8.2f %8.2f\n", label,
                  t["mean"].get<double>(), t["p50"].get<double>(), t["p99"].get<double>(),
                  t["max"].get<double>());
    s += buf;
  }
  return s;
}

}  // namespace ft
