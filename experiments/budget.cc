#include "experiments/budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "engine/file_io.h"
#include "engine/random.h"
#include "engine/scenario_key.h"
#include "experiments/batch.h"
#include "experiments/batch_plan.h"
#include "experiments/batch_summary.h"
#include "experiments/run.h"
#include "render/budget_figure.h"
#include "vehicle/plant_registry.h"
#include "vehicle/tractor_geometry.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The floor of steering.lag_s's range: the servo as fast as the key allows.
constexpr const char* kMinimumSteeringLag = "0.001";
constexpr const char* kStripsMetric = "time_error_true_strips_mean_m";
constexpr const char* kHeadlandsMetric = "time_error_true_headlands_mean_m";

/// Builds the rows, each from the scenario's own values.
class RowBuilder {
 public:
  explicit RowBuilder(const Scenario& base)
      : base_(base), bullet_(base.getString("plant") == "bullet") {}

  /// A row; "" for `why_not` makes it applicable when it changes a value.
  void add(std::string name, std::string removes,
           std::vector<std::pair<std::string, std::string>> settings, std::string why_not = "") {
    BudgetRow r;
    r.name = std::move(name);
    r.removes = std::move(removes);
    // Only the values that change: a row that changes nothing is not applicable.
    for (auto& [key, value] : settings) {
      Scenario probe = base_;
      probe.set(key, value, "budget row " + r.name);
      if (probe.text(key) != base_.text(key)) r.settings.emplace_back(key, probe.text(key));
    }
    if (why_not.empty() && r.settings.empty()) {
      why_not = "the scenario does not have it (the settings change nothing)";
    }
    r.applicable = why_not.empty();
    r.not_applicable = why_not;
    if (!r.applicable) r.settings.clear();
    rows_.push_back(std::move(r));
  }

  bool bullet() const { return bullet_; }
  /// Why a row of the Bullet tractor does not apply here, or "".
  std::string bulletOnly() const {
    return bullet_ ? "" : "the plant '" + base_.getString("plant") + "' is not the Bullet tractor";
  }
  /// Why a sensor's noise row does not apply here, or "".
  std::string sensorNoise(const std::string& sensor, const std::string& sigma_key) const {
    if (base_.getString("estimator") == "truth") return "the truth estimator reads no sensor";
    if (!base_.getBool("sensors.noise")) return "sensors.noise is false";
    if (!base_.getBool("sensors." + sensor + ".noise"))
      return "sensors." + sensor + ".noise is false";
    if (base_.getDouble("sensors." + sensor + "." + sigma_key) == 0.0 &&
        !(sensor == "gps" && bullet_)) {
      return "sensors." + sensor + "." + sigma_key + " is 0";
    }
    return "";
  }

  std::vector<BudgetRow> take() { return std::move(rows_); }

 private:
  const Scenario& base_;
  bool bullet_;
  std::vector<BudgetRow> rows_;
};

/// The antenna's height at which it sits on the rear axle's line (tractor_geometry.cc: heights
/// are over the ground at rest, the rear hubs r - d above it), so that roll and pitch move it
/// with the rear axle's centre instead of swinging it on the roll bar.
std::string axleHeightText(const Scenario& base) {
  const TractorOptions o = tractorOptionsFrom(base);
  const TractorGeometry g = tractorGeometry(o);
  return formatDoubleExact(o.rear.radius_m - g.static_deflection_rear_m);
}

std::size_t metricIndex(const char* name) {
  const auto& m = headlineMetrics();
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (std::string(m[i].name) == name) return i;
  }
  throw std::logic_error(std::string("budget: no headline metric ") + name);
}

/// The multi-key --vary of the baseline and the applicable rows: the union of their keys, the
/// baseline's values where a row leaves a key alone. Empty when no row applies.
std::vector<std::string> varyArguments(const Scenario& base, const std::vector<BudgetRow>& rows) {
  std::vector<std::string> keys;
  for (const BudgetRow& r : rows) {
    for (const auto& [k, v] : r.settings) {
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  }
  if (keys.empty()) return {};
  const auto valuesOf = [&](const BudgetRow* r) {
    std::string text;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      std::string v = base.text(keys[i]);
      if (r != nullptr) {
        for (const auto& [k, value] : r->settings) {
          if (k == keys[i]) v = value;
        }
      }
      if (v.find_first_of("+,") != std::string::npos) {
        throw ScenarioError("budget", keys[i],
                            "the value '" + v +
                                "' holds '+' or ',', which a batch's --vary "
                                "cannot carry; write the number without them");
      }
      text += (i ? "+" : "") + v;
    }
    return text;
  };
  std::string arg;
  for (std::size_t i = 0; i < keys.size(); ++i) arg += (i ? "+" : "") + keys[i];
  arg += "=" + valuesOf(nullptr);
  for (const BudgetRow& r : rows) {
    if (r.applicable) arg += "," + valuesOf(&r);
  }
  return {arg};
}

BudgetMetric metricOf(const std::vector<double>& row, const std::vector<double>* baseline,
                      std::uint64_t seed, const BootstrapOptions& bootstrap) {
  BudgetMetric m;
  m.per_seed_m = row;
  std::vector<double> ok;
  for (double v : row) {
    if (std::isfinite(v)) ok.push_back(v);
  }
  m.median_m = statistic(ok, Statistic::kMedian);
  if (baseline == nullptr) {
    m.difference_m = m.share = kNaN;
    m.difference_ci95_m = {kNaN, kNaN};
    m.pairs = static_cast<int>(ok.size());
    return m;
  }
  std::vector<double> d;
  std::vector<double> base_ok;
  for (std::size_t s = 0; s < row.size(); ++s) {
    if (std::isfinite((*baseline)[s])) base_ok.push_back((*baseline)[s]);
    if (std::isfinite(row[s]) && std::isfinite((*baseline)[s]))
      d.push_back((*baseline)[s] - row[s]);
  }
  m.pairs = static_cast<int>(d.size());
  m.difference_m = statistic(d, Statistic::kMedian);
  m.difference_ci95_m = bootstrapInterval(d, Statistic::kMedian, seed, bootstrap);
  m.share = m.difference_m / statistic(base_ok, Statistic::kMedian);
  return m;
}

Json numberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json metricJson(const BudgetMetric& m, bool baseline) {
  Json j;
  j["median_m"] = numberOrNull(m.median_m);
  Json per_seed = Json::array();
  for (double v : m.per_seed_m) per_seed.push_back(numberOrNull(v));
  j["per_seed_m"] = per_seed;
  if (!baseline) {
    j["pairs"] = m.pairs;
    j["difference_m"] = numberOrNull(m.difference_m);
    j["difference_ci95_m"] = {numberOrNull(m.difference_ci95_m.lo),
                              numberOrNull(m.difference_ci95_m.hi)};
    j["share"] = numberOrNull(m.share);
  }
  return j;
}

std::string cell(double v) { return std::isfinite(v) ? formatDoubleExact(v) : ""; }

std::string settingsText(const BudgetRow& r) {
  std::string s;
  for (const auto& [k, v] : r.settings) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

BudgetFigureRow figureRow(const BudgetRowResult& r) {
  BudgetFigureRow f;
  f.name = r.row.name;
  f.applicable = r.row.applicable;
  for (const auto& [m, out] :
       {std::pair{&r.strips, &f.strips}, std::pair{&r.headlands, &f.headlands}}) {
    out->value_m = m->difference_m;
    out->lo_m = m->difference_ci95_m.lo;
    out->hi_m = m->difference_ci95_m.hi;
  }
  return f;
}

}  // namespace

std::vector<BudgetRow> budgetRows(const Scenario& base) {
  RowBuilder b(base);
  const std::string bullet = b.bulletOnly();
  b.add("bumps", "the field's bumps: a flat field", {{"terrain.bump_rms_m", "0"}}, bullet);
  b.add("gps_noise", "the GPS fix's position error (core, tails, multipath, float bias)",
        {{"sensors.gps.noise", "false"}}, b.sensorNoise("gps", "sigma_m"));
  b.add("steer_angle_noise", "the steering potentiometer's noise",
        {{"sensors.steer_angle.noise", "false"}}, b.sensorNoise("steer_angle", "sigma_rad"));
  b.add("wheel_speed_noise", "the wheel-speed sensor's noise",
        {{"sensors.wheel_speed.noise", "false"}}, b.sensorNoise("wheel_speed", "sigma_mps"));
  b.add("steer_rate_noise", "the steering-rate sensor's noise",
        {{"sensors.steer_rate.noise", "false"}}, b.sensorNoise("steer_rate", "sigma_radps"));
  b.add("antenna_sway", "the antenna's sway on the roll bar: the antenna at the rear axle's height",
        {{"sensors.gps.antenna_height_m", b.bullet() ? axleHeightText(base) : "2"}}, bullet);
  {
    // Random dropouts happen only with noise on (gps_sensor.h); the scheduled one always.
    std::vector<std::pair<std::string, std::string>> s = {{"sensors.gps.dropout_start_s", "-1"}};
    if (b.bullet() && base.getBool("sensors.noise")) {
      s.emplace_back("sensors.gps.dropout_rate_per_s", "0");
    }
    b.add("gps_faults", "GPS dropouts, random and scheduled", s,
          base.getString("estimator") == "truth" ? "the truth estimator reads no sensor" : "");
  }
  b.add("actuator_lag", "the steering servo's lag, to the key's floor of 1 ms",
        {{"steering.lag_s", kMinimumSteeringLag}}, bullet);
  // An ideal loop has no error to compensate, and the compensation's gain assumes the drive's
  // lag: on a loop without lag its correction feeds back on itself each sample (gain 2 of the
  // fieldtrack stack doubles and flips it until its bound), so the row takes both out.
  b.add("wheel_speed_loop",
        "the wheel-speed loop's error: the driven axles at exactly the commanded speed, with no "
        "compensation of it",
        {{"vehicle.ideal_speed_loop", "true"},
         {"speed_loop.gain", "0"},
         {"speed_loop.integral_gain_1ps", "0"}},
        !bullet.empty() ? bullet
        : base.getBool("vehicle.ideal_speed_loop")
            ? "vehicle.ideal_speed_loop is true: the loop is ideal"
            : "");
  b.add("slip_variation", "the soil patches: one uniform soil", {{"terrain.patch_fraction", "0"}},
        !bullet.empty() ? bullet
        : base.getDouble("terrain.patch_fraction") == 0.0
            ? "terrain.patch_fraction is 0: the field is one soil"
            : "");
  b.add("estimation", "estimation itself: the controller gets the true state",
        {{"estimator", "truth"}});

  std::vector<BudgetRow> rows = b.take();
  BudgetRow all;
  all.name = "all";
  all.removes = "every applicable source above together: the floor";
  std::string only;
  int applicable = 0;
  for (const BudgetRow& r : rows) {
    if (!r.applicable) continue;
    ++applicable;
    only = r.name;
    for (const auto& kv : r.settings) all.settings.push_back(kv);
  }
  if (applicable < 2) {
    all.applicable = false;
    all.not_applicable =
        applicable == 0 ? "no source applies" : "one source applies: the floor is the row " + only;
    all.settings.clear();
  }
  rows.push_back(std::move(all));
  return rows;
}

std::vector<BudgetRowResult> budgetResults(const Scenario& base, int seeds, const std::string& dir,
                                           const BootstrapOptions& bootstrap) {
  const std::vector<BudgetRow> rows = budgetRows(base);
  const BatchPlan plan(base, seeds, varyArguments(base, rows));
  const std::size_t strips = metricIndex(kStripsMetric), headlands = metricIndex(kHeadlandsMetric);
  const int alternatives = static_cast<int>(plan.alternatives().size());

  // Alternative 0 is the baseline, alternative a >= 1 the a-th applicable row.
  std::vector<BudgetRowResult> out;
  BudgetRow baseline;
  baseline.name = "baseline";
  baseline.removes = "nothing: the scenario as given";
  std::vector<const BudgetRow*> by_alternative = {&baseline};
  for (const BudgetRow& r : rows) {
    if (r.applicable) by_alternative.push_back(&r);
  }
  std::map<std::string, int> alternative_of;
  for (int a = 0; a < alternatives; ++a) alternative_of[by_alternative[a]->name] = a;

  std::vector<std::vector<double>> strip_e(alternatives, std::vector<double>(seeds, kNaN));
  std::vector<std::vector<double>> headland_e = strip_e;
  std::vector<std::array<int, 3>> counts(alternatives, {0, 0, 0});
  for (int k = 0; k < plan.runCount(); ++k) {
    const RunRecord rec = readRunRecord(plan, dir, k);
    const int a = plan.alternativeOf(k), s = plan.seedIndexOf(k);
    ++counts[a][static_cast<int>(rec.status)];
    if (rec.status != RunStatus::kOk) continue;
    strip_e[a][s] = rec.metrics[strips];
    headland_e[a][s] = rec.metrics[headlands];
  }
  const auto seedOf = [&](const std::string& what) {
    return deriveSeed(plan.batchSeed(), "budget.bootstrap." + what);
  };
  const auto result = [&](const BudgetRow& row, int a) {
    BudgetRowResult r;
    r.row = row;
    if (a < 0) return r;
    r.ok = counts[a][static_cast<int>(RunStatus::kOk)];
    r.failed = counts[a][static_cast<int>(RunStatus::kFailed)];
    r.missing = counts[a][static_cast<int>(RunStatus::kMissing)];
    const bool is_base = a == 0;
    r.strips = metricOf(strip_e[a], is_base ? nullptr : &strip_e[0], seedOf(row.name + ".strips"),
                        bootstrap);
    r.headlands = metricOf(headland_e[a], is_base ? nullptr : &headland_e[0],
                           seedOf(row.name + ".headlands"), bootstrap);
    return r;
  };
  out.push_back(result(baseline, 0));
  for (const BudgetRow& row : rows)
    out.push_back(result(row, row.applicable ? alternative_of.at(row.name) : -1));
  return out;
}

Json budgetJson(const Scenario& base, int seeds, const std::vector<BudgetRowResult>& rows,
                const BootstrapOptions& bootstrap) {
  const BatchPlan plan(base, seeds, varyArguments(base, budgetRows(base)));
  Json j;
  j["schema_version"] = 1;
  j["fieldtrack_version"] = versionString();
  bool complete = true;
  for (const BudgetRowResult& r : rows) complete = complete && r.missing == 0;
  j["complete"] = complete;
  j["metrics"] = {{"strips", kStripsMetric}, {"headlands", kHeadlandsMetric}};
  j["seeds"] = seeds;
  j["batch_seed"] = plan.batchSeed();
  Json run_seeds = Json::array();
  for (int s = 0; s < seeds; ++s) run_seeds.push_back(plan.seedOf(s));
  j["run_seeds"] = run_seeds;
  j["bootstrap"] = {{"method", "percentile"},
                    {"statistic", "median of the paired differences"},
                    {"resamples", bootstrap.resamples},
                    {"confidence", bootstrap.confidence}};
  Json scenario = Json::object();
  for (const KeySpec& k : scenarioKeys()) scenario[k.name] = base.text(k.name);
  j["scenario"] = scenario;
  Json list = Json::array();
  for (const BudgetRowResult& r : rows) {
    Json row;
    row["name"] = r.row.name;
    row["removes"] = r.row.removes;
    row["applicable"] = r.row.applicable;
    row["not_applicable"] = r.row.applicable ? Json(nullptr) : Json(r.row.not_applicable);
    Json settings = Json::object();
    for (const auto& [k, v] : r.row.settings) settings[k] = v;
    row["settings"] = settings;
    if (r.row.applicable) {
      row["runs"] = {{"ok", r.ok}, {"failed", r.failed}, {"missing", r.missing}};
      const bool is_base = r.row.name == "baseline";
      row["strips"] = metricJson(r.strips, is_base);
      row["headlands"] = metricJson(r.headlands, is_base);
    }
    list.push_back(row);
  }
  j["rows"] = list;
  return j;
}

std::string budgetCsv(const std::vector<BudgetRowResult>& rows) {
  std::string out =
      "row,applicable,settings,ok,failed,strips_median_m,strips_difference_m,"
      "strips_difference_lo_m,strips_difference_hi_m,strips_share,headlands_median_m,"
      "headlands_difference_m,headlands_difference_lo_m,headlands_difference_hi_m,"
      "headlands_share\n";
  for (const BudgetRowResult& r : rows) {
    out += r.row.name + "," + (r.row.applicable ? "true" : "false") + ",\"" + settingsText(r.row) +
           "\",";
    if (!r.row.applicable) {
      out += ",,,,,,,,,,,\n";  // ok, failed and the ten numbers
      continue;
    }
    out += std::to_string(r.ok) + "," + std::to_string(r.failed);
    for (const BudgetMetric* m : {&r.strips, &r.headlands}) {
      out += "," + cell(m->median_m) + "," + cell(m->difference_m) + "," +
             cell(m->difference_ci95_m.lo) + "," + cell(m->difference_ci95_m.hi) + "," +
             cell(m->share);
    }
    out += "\n";
  }
  return out;
}

std::string budgetTable(const std::vector<BudgetRowResult>& rows) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "%-18s %8s %26s %6s %9s %26s %6s\n", "row", "strips",
                "removed [95% CI]", "share", "headlands", "removed [95% CI]", "share");
  out += line;
  const auto fmt = [](double v, const char* f) {
    char b[32];
    if (!std::isfinite(v)) return std::string("-");
    std::snprintf(b, sizeof b, f, v);
    return std::string(b);
  };
  for (const BudgetRowResult& r : rows) {
    if (!r.row.applicable) {
      std::snprintf(line, sizeof line, "%-18s not applicable: %s\n", r.row.name.c_str(),
                    r.row.not_applicable.c_str());
      out += line;
      continue;
    }
    std::string cols;
    for (const BudgetMetric* m : {&r.strips, &r.headlands}) {
      const std::string removed = r.row.name == "baseline"
                                      ? ""
                                      : fmt(m->difference_m, "%+.3f") + " [" +
                                            fmt(m->difference_ci95_m.lo, "%+.3f") + ", " +
                                            fmt(m->difference_ci95_m.hi, "%+.3f") + "]";
      const std::string share = r.row.name == "baseline" ? "" : fmt(100.0 * m->share, "%.0f%%");
      std::snprintf(line, sizeof line, " %*s %26s %6s", m == &r.strips ? 8 : 9,
                    fmt(m->median_m, "%.3f").c_str(), removed.c_str(), share.c_str());
      cols += line;
    }
    out += (r.row.name + std::string(r.row.name.size() < 18 ? 18 - r.row.name.size() : 1, ' ')) +
           cols +
           (r.failed + r.missing > 0 ? "  (" + std::to_string(r.failed) + " failed, " +
                                           std::to_string(r.missing) + " missing)"
                                     : "") +
           "\n";
  }
  return out;
}

int runBudget(const Scenario& base, const BudgetOptions& options) {
  if (options.seeds < 1) {
    throw ScenarioError("--seeds", "",
                        "expected at least 1, found " + std::to_string(options.seeds));
  }
  if (options.out_dir.empty()) throw ScenarioError("--out", "", "a budget directory is required");
  const std::vector<BudgetRow> rows = budgetRows(base);
  BatchOptions batch;
  batch.runs = options.seeds;
  batch.vary = varyArguments(base, rows);
  batch.jobs = options.jobs;
  batch.out_dir = options.out_dir;
  batch.plugins = options.plugins;
  batch.write_outputs = false;
  batch.run_in_child = options.run_in_child;
  const int status = runBatch(base, batch);
  if (status != 0) return status;

  const std::vector<BudgetRowResult> results =
      budgetResults(base, options.seeds, options.out_dir, options.bootstrap);
  const fs::path dir(options.out_dir);
  writeFileAtomically(dir / "budget.json",
                      budgetJson(base, options.seeds, results, options.bootstrap).dump(2) + "\n");
  writeFileAtomically(dir / "budget.csv", budgetCsv(results));
  std::vector<BudgetFigureRow> figure;
  for (const BudgetRowResult& r : results) {
    if (r.row.name != "baseline") figure.push_back(figureRow(r));
  }
  writeBudgetFigure((dir / "budget").string(), figure, results.front().strips.median_m,
                    results.front().headlands.median_m, options.seeds);
  std::printf(
      "error budget over %d seed%s: true time-based error, median over seeds of each run's mean "
      "[m]; removed = median paired difference baseline - row\n%s",
      options.seeds, options.seeds == 1 ? "" : "s", budgetTable(results).c_str());
  std::printf("wrote %s, %s and %s.png\n", (dir / "budget.json").c_str(),
              (dir / "budget.csv").c_str(), (dir / "budget").c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace ft
