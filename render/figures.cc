#include "render/figures.h"
#include "render/paper_table1.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "engine/file_io.h"
#include "render/styles.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using plot::Axes;
using plot::Figure;
using plot::LegendPlace;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / M_PI;

// Page layout in millimetres: single-column width; the left margin holds the y tick labels and
// the rotated y label, the bottom margin the x tick labels and the x label, a band above a panel
// its legend (one row per kLegendRowMm) and its panel label.
constexpr double kWidthMm = plot::kSingleColumnMm;
constexpr double kLeftMm = 15.0;
constexpr double kRightMm = 2.5;
constexpr double kPlotWidthMm = kWidthMm - kLeftMm - kRightMm;
constexpr double kBottomMm = 10.0;
constexpr double kLegendRowMm = 9.5 / plot::kPointsPerMm;
constexpr double kBandMm = 1.5 + kLegendRowMm + 1.5;  // a one-row legend band above a panel
constexpr double kPanelHeightMm = 25.0;
constexpr int kTimeTicks = 8;

// The paper's "overall" rows: the MHE's and the NMPC's two phases together.
constexpr double kPaperMheOverall[] = {1.00, 1.30};
constexpr double kPaperNmpcOverall[] = {1.90, 3.16};

std::vector<double> scaled(std::vector<double> v, double k) {
  for (double& x : v) x *= k;
  return v;
}

std::vector<double> column(const RunData& run, const std::string& name) {
  return run.samples.numbers(name);
}

// The column, or nothing when an older run directory lacks it.
std::vector<double> optionalColumn(const RunData& run, const std::string& name) {
  return run.samples.has(name) ? run.samples.numbers(name) : std::vector<double>();
}

// A continuous angle: steps of more than π between samples are taken as wraps.
std::vector<double> unwrap(std::vector<double> a) {
  double offset = 0.0, last = kNaN;
  for (double& v : a) {
    if (!std::isfinite(v)) continue;
    if (std::isfinite(last)) {
      const double d = v + offset - last;
      offset -= 2.0 * M_PI * std::round(d / (2.0 * M_PI));
    }
    v += offset;
    last = v;
  }
  return a;
}

// Shifts `a` by whole turns so that its first finite value lies within π of `ref`'s.
std::vector<double> alignTurns(std::vector<double> a, const std::vector<double>& ref) {
  for (std::size_t i = 0; i < a.size() && i < ref.size(); ++i) {
    if (std::isfinite(a[i]) && std::isfinite(ref[i])) {
      const double k = std::round((ref[i] - a[i]) / (2.0 * M_PI));
      for (double& v : a) v += 2.0 * M_PI * k;
      break;
    }
  }
  return a;
}

double samplePeriod(const std::vector<double>& t) {
  if (t.size() < 2) return 0.2;
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// Contiguous runs of `segment == name`, each from its first sample to one period past its last.
std::vector<std::pair<double, double>> segmentSpans(const RunData& run, const std::string& name) {
  const std::vector<double> t = column(run, "t_s");
  const std::vector<std::string> seg = run.samples.strings("segment");
  const double dt = samplePeriod(t);
  std::vector<std::pair<double, double>> spans;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (seg[i] != name) continue;
    if (i > 0 && seg[i - 1] == name && !spans.empty()) {
      spans.back().second = t[i] + dt;
    } else {
      spans.emplace_back(t[i], t[i] + dt);
    }
  }
  return spans;
}

void timeAxis(Axes& a, const std::vector<double>& t, bool labels) {
  const double t_end = t.empty() ? 1.0 : std::max(t.back(), 1e-3);
  a.setXLimits(0.0, t_end);
  a.setTickTarget(kTimeTicks, 5);
  a.setXTickLabels(labels);
  if (labels) a.setXLabel("t (s)");
}

std::string boundLabel(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "\u00b1%g%s", std::round(v * 10.0) / 10.0, unit);
  return buf;
}

// --- Fig. 5 ------------------------------------------------------------------------------------

RunFigure fig5Paths(const RunData& run) {
  const std::vector<double> t = column(run, "t_s");
  const std::vector<double> rx = column(run, "ref_x_m"), ry = column(run, "ref_y_m");
  const std::vector<double> tx = column(run, "true_x_m"), ty = column(run, "true_y_m");
  const std::vector<double> ex = column(run, "est_x_m"), ey = column(run, "est_y_m");
  const std::vector<double> valid = column(run, "gps_valid");
  const std::vector<double> gx = optionalColumn(run, "meas_gps_x_m");
  const std::vector<double> gy = optionalColumn(run, "meas_gps_y_m");
  const bool have_gps = !gx.empty() && !gy.empty();

  // Valid fixes and invalid ones apart; an invalid fix without coordinates is marked where the
  // tractor truly was, so that the reader still sees when and where the GPS failed.
  std::vector<double> vx, vy, ix, iy;
  if (have_gps) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      const bool ok = valid[i] != 0.0;
      const bool finite = std::isfinite(gx[i]) && std::isfinite(gy[i]);
      vx.push_back(ok && finite ? gx[i] : kNaN);
      vy.push_back(ok && finite ? gy[i] : kNaN);
      ix.push_back(ok ? kNaN : (finite ? gx[i] : tx[i]));
      iy.push_back(ok ? kNaN : (finite ? gy[i] : ty[i]));
    }
  }
  const bool any_invalid =
      std::any_of(ix.begin(), ix.end(), [](double v) { return std::isfinite(v); });

  // The plot's height follows the field's aspect so that equal axes waste no space.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto extend = [](const std::vector<double>& v, double& lo, double& hi) {
    for (const double x : v) {
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    }
  };
  for (const auto* v : {&rx, &tx, &ex}) extend(*v, x0, x1);
  for (const auto* v : {&ry, &ty, &ey}) extend(*v, y0, y1);
  extend(vx, x0, x1);
  extend(vy, y0, y1);
  const double aspect = (x1 > x0 && y1 > y0) ? (y1 - y0) / (x1 - x0) : 1.0;
  const double plot_h = std::clamp(kPlotWidthMm * aspect, 40.0, 110.0);
  const int legend_rows = 2;
  const double top = 1.5 + legend_rows * kLegendRowMm + 1.5;

  RunFigure f{"fig5_paths",
              "Fig. 5: reference, estimated and true paths",
              Figure(kWidthMm, top + plot_h + kBottomMm),
              {}};
  Axes& a = f.figure.addAxes(kLeftMm, top, kPlotWidthMm, plot_h);
  a.setEqualAspect(true);
  a.setXLabel("x east (m)");
  a.setYLabel("y north (m)");
  a.setTickTarget(7, 7);
  a.setLegend(LegendPlace::kAbove, 3);
  a.series(rx, ry, plot::style::reference(), "reference");
  a.series(tx, ty, plot::style::truth(), "true");
  a.series(ex, ey, plot::style::estimate(), "estimate");
  if (have_gps) a.series(vx, vy, plot::style::measurement(), "GPS fix");
  if (any_invalid) a.series(ix, iy, plot::style::invalidMeasurement(), "GPS fix, invalid");
  if (!tx.empty()) a.series({tx[0]}, {ty[0]}, plot::style::start(), "start");

  f.data = {{"t_s", t, {}},       {"ref_x_m", rx, {}},     {"ref_y_m", ry, {}},
            {"true_x_m", tx, {}}, {"true_y_m", ty, {}},    {"est_x_m", ex, {}},
            {"est_y_m", ey, {}},  {"gps_valid", valid, {}}};
  if (have_gps) {
    f.data.push_back({"meas_gps_x_m", gx, {}});
    f.data.push_back({"meas_gps_y_m", gy, {}});
  }
  return f;
}

// --- Fig. 6 ------------------------------------------------------------------------------------

RunFigure fig6Inputs(const RunData& run) {
  const std::vector<double> t = column(run, "t_s");
  const std::vector<double> u1 = column(run, "cmd_u1_mps");
  const std::vector<double> u2 = scaled(column(run, "cmd_u2_radps"), kRadToDeg);
  const std::vector<double> u1_true = optionalColumn(run, "true_u1_mps");
  const std::vector<double> u1_meas = optionalColumn(run, "meas_u1_mps");
  const std::vector<double> u2_true = scaled(optionalColumn(run, "true_u2_radps"), kRadToDeg);
  const std::vector<double> d_est = scaled(optionalColumn(run, "est_delta_rad"), kRadToDeg);
  const std::vector<double> d_true = scaled(optionalColumn(run, "true_delta_rad"), kRadToDeg);
  const std::vector<double> d_meas = scaled(optionalColumn(run, "meas_delta_rad"), kRadToDeg);
  const double rate_max = run.steer_rate_max_radps * kRadToDeg;
  const double angle_max = run.steer_angle_max_rad * kRadToDeg;

  // One legend above the three panels speaks for all of them: the styles are the same in each.
  const double top = kBandMm + kLegendRowMm;
  const double height = top + 3.0 * kPanelHeightMm + 2.0 * kBandMm + kBottomMm;
  RunFigure f{
      "fig6_inputs", "Fig. 6: NMPC output and steering angle", Figure(kWidthMm, height), {}};
  auto panel = [&](int k) -> Axes& {
    Axes& a = f.figure.addAxes(kLeftMm, top + k * (kPanelHeightMm + kBandMm), kPlotWidthMm,
                               kPanelHeightMm);
    timeAxis(a, t, k == 2);
    return a;
  };
  const double t_end = t.empty() ? 0.0 : t.back();
  auto boundNote = [&](Axes& a, double bound, const char* unit) {
    a.setPadFraction(0.08);
    a.annotate(t_end, bound, boundLabel(bound, unit), plot::HAlign::kRight, plot::VAlign::kTop,
               -2.0, 2.0);
  };

  Axes& a = panel(0);
  a.setPanelLabel("(a)");
  a.setYLabel("u\u2081 (m/s)");
  a.setLegend(LegendPlace::kAbove, 3);
  if (!u1_meas.empty() || !d_meas.empty()) a.legendEntry(plot::style::measurement(), "measured");
  a.legendEntry(plot::style::truth(), "true");
  a.legendEntry(plot::style::command(), "command");
  if (!d_est.empty()) a.legendEntry(plot::style::estimate(), "estimate");
  a.legendEntry(plot::style::bound(), "bound");
  if (!u1_meas.empty()) a.series(t, u1_meas, plot::style::measurement());
  if (!u1_true.empty()) a.series(t, u1_true, plot::style::truth());
  a.series(t, u1, plot::style::command());

  Axes& b = panel(1);
  b.setPanelLabel("(b)");
  b.setYLabel("u\u2082 (\u00b0/s)");
  b.hline(rate_max, plot::style::bound());
  b.hline(-rate_max, plot::style::bound());
  boundNote(b, rate_max, "\u00b0/s");
  if (!u2_true.empty()) b.series(t, u2_true, plot::style::truth());
  b.series(t, u2, plot::style::command());

  Axes& c = panel(2);
  c.setPanelLabel("(c)");
  c.setYLabel("\u03b4 (\u00b0)");
  c.hline(angle_max, plot::style::bound());
  c.hline(-angle_max, plot::style::bound());
  boundNote(c, angle_max, "\u00b0");
  if (!d_meas.empty()) c.series(t, d_meas, plot::style::measurement());
  if (!d_true.empty()) c.series(t, d_true, plot::style::truth());
  if (!d_est.empty()) c.series(t, d_est, plot::style::estimate());

  f.data = {{"t_s", t, {}}, {"cmd_u1_mps", u1, {}}, {"cmd_u2_degps", u2, {}}};
  if (!u1_true.empty()) f.data.push_back({"true_u1_mps", u1_true, {}});
  if (!u1_meas.empty()) f.data.push_back({"meas_u1_mps", u1_meas, {}});
  if (!u2_true.empty()) f.data.push_back({"true_u2_degps", u2_true, {}});
  if (!d_est.empty()) f.data.push_back({"est_delta_deg", d_est, {}});
  if (!d_true.empty()) f.data.push_back({"true_delta_deg", d_true, {}});
  if (!d_meas.empty()) f.data.push_back({"meas_delta_deg", d_meas, {}});
  f.data.push_back({"steer_rate_max_degps", std::vector<double>(t.size(), rate_max), {}});
  f.data.push_back({"steer_angle_max_deg", std::vector<double>(t.size(), angle_max), {}});
  return f;
}

// --- Fig. 7 ------------------------------------------------------------------------------------

RunFigure fig7Estimates(const RunData& run) {
  constexpr double kParamBound = 1.0;  // κ, μ ≤ 1: slip only ever reduces speed and steering
  const std::vector<double> t = column(run, "t_s");
  const std::vector<double> b_true = scaled(unwrap(column(run, "true_heading_rad")), kRadToDeg);
  const std::vector<double> b_est = scaled(
      alignTurns(unwrap(column(run, "est_heading_rad")), unwrap(column(run, "true_heading_rad"))),
      kRadToDeg);
  const std::vector<double> k_est = column(run, "est_kappa"), k_true = column(run, "true_kappa");
  const std::vector<double> m_est = column(run, "est_mu"), m_true = column(run, "true_mu");

  const double top = kBandMm;
  const double height = top + 3.0 * kPanelHeightMm + 2.0 * kBandMm + kBottomMm;
  RunFigure f{"fig7_estimates", "Fig. 7: MHE output", Figure(kWidthMm, height), {}};
  auto panel = [&](int k) -> Axes& {
    Axes& a = f.figure.addAxes(kLeftMm, top + k * (kPanelHeightMm + kBandMm), kPlotWidthMm,
                               kPanelHeightMm);
    timeAxis(a, t, k == 2);
    return a;
  };

  Axes& a = panel(0);
  a.setPanelLabel("(a)");
  a.setYLabel("\u03b2 (\u00b0)");
  a.setLegend(LegendPlace::kAbove, 3);
  a.legendEntry(plot::style::truth(), "true");
  a.legendEntry(plot::style::estimate(), "estimate");
  a.legendEntry(plot::style::bound(), "bound 1");
  a.series(t, b_true, plot::style::truth());
  a.series(t, b_est, plot::style::estimate());

  Axes& b = panel(1);
  b.setPanelLabel("(b)");
  b.setYLabel("\u03ba (\u2013)");
  b.setPadFraction(0.12);
  b.hline(kParamBound, plot::style::bound());
  b.series(t, k_true, plot::style::truth());
  b.series(t, k_est, plot::style::estimate());

  Axes& c = panel(2);
  c.setPanelLabel("(c)");
  c.setYLabel("\u03bc (\u2013)");
  c.setPadFraction(0.12);
  c.hline(kParamBound, plot::style::bound());
  c.series(t, m_true, plot::style::truth());
  c.series(t, m_est, plot::style::estimate());

  f.data = {
      {"t_s", t, {}},           {"est_heading_deg", b_est, {}}, {"true_heading_deg", b_true, {}},
      {"est_kappa", k_est, {}}, {"true_kappa", k_true, {}},     {"est_mu", m_est, {}},
      {"true_mu", m_true, {}}};
  return f;
}

// --- Fig. 8 ------------------------------------------------------------------------------------

RunFigure fig8Error(const RunData& run) {
  const std::vector<double> t = column(run, "t_s");
  const std::vector<double> e_est = optionalColumn(run, "time_error_est_m");
  const std::vector<double> e_true = optionalColumn(run, "time_error_true_m");
  const std::vector<std::string> seg = run.samples.strings("segment");

  // The approach from the off-track start dwarfs the error on the track; when it does, a second
  // panel over the same time shows the scored part at its own scale (the approach runs off it).
  const double scoring_start = std::isfinite(run.scoring_start_s) ? run.scoring_start_s : 0.0;
  double e_max = 0.0, e_max_scored = 0.0;
  for (const std::vector<double>* e : {&e_est, &e_true}) {
    for (std::size_t i = 0; i < e->size(); ++i) {
      if (!std::isfinite((*e)[i])) continue;
      e_max = std::max(e_max, (*e)[i]);
      if (t[i] >= scoring_start) e_max_scored = std::max(e_max_scored, (*e)[i]);
    }
  }
  constexpr double kZoomRatio = 3.0;
  const bool zoom = e_max_scored > 0.0 && e_max > kZoomRatio * e_max_scored;
  const double plot_h = zoom ? 32.0 : 45.0;
  const double top = kBandMm + kLegendRowMm;  // a legend of two rows
  const double height = top + plot_h + (zoom ? kBandMm + plot_h : 0.0) + kBottomMm;
  RunFigure f{"fig8_error",
              "Fig. 8: tracking error to the time-based reference",
              Figure(kWidthMm, height),
              {}};

  const auto spans = segmentSpans(run, "headland");
  auto panel = [&](int k, double y_max) {
    Axes& a = f.figure.addAxes(kLeftMm, top + k * (plot_h + kBandMm), kPlotWidthMm, plot_h);
    timeAxis(a, t, k == (zoom ? 1 : 0));
    a.setYLabel("error (m)");
    const std::string turn = k == 0 ? "headland turn" : "";
    for (const auto& [t0, t1] : spans) {
      a.xspan(t0, t1, plot::style::kHeadlandFill, plot::style::kHeadlandOpacity, turn);
    }
    if (std::isfinite(run.scoring_start_s)) {
      a.vline(run.scoring_start_s, plot::style::event(), k == 0 ? "scoring start" : "");
    }
    if (!e_true.empty()) a.series(t, e_true, plot::style::truth(), k == 0 ? "true" : "");
    if (!e_est.empty()) a.series(t, e_est, plot::style::estimate(), k == 0 ? "estimate" : "");
    // Errors are non-negative: the axis starts at 0, padded above only.
    a.setYLimits(0.0, y_max > 0.0 ? 1.06 * y_max : 1.0);
    return &a;
  };
  Axes* whole = panel(0, e_max);
  whole->setLegend(LegendPlace::kAbove, 2);
  if (zoom) {
    whole->setPanelLabel("(a)");
    panel(1, e_max_scored)->setPanelLabel("(b)");
  }

  std::vector<double> headland(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) headland[i] = seg[i] == "headland" ? 1.0 : 0.0;
  f.data = {{"t_s", t, {}}, {"segment", {}, seg}, {"headland", headland, {}}};
  if (!e_est.empty()) f.data.push_back({"time_error_est_m", e_est, {}});
  if (!e_true.empty()) f.data.push_back({"time_error_true_m", e_true, {}});
  return f;
}

// --- Table 1 -----------------------------------------------------------------------------------

struct TableRow {
  std::string label;
  double mean_ms, p99_ms, max_ms;  // ours; NaN where unknown
  double paper_avg_ms, paper_max_ms;
  bool overall;
};

const PhaseTiming* findPhase(const RunData& run, const std::string& name) {
  for (const PhaseTiming& p : run.phases) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// The p99 and max of two phases summed per sample, from timing.csv; NaN without it.
std::pair<double, double> overallTail(const RunData& run, const char* a, const char* b) {
  const std::string ca = std::string(a) + "_us", cb = std::string(b) + "_us";
  if (!run.timing || !run.timing->has(ca) || !run.timing->has(cb)) return {kNaN, kNaN};
  const std::vector<double> x = run.timing->numbers(ca), y = run.timing->numbers(cb);
  std::vector<double> s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i] + y[i])) s.push_back(x[i] + y[i]);
  }
  if (s.empty()) return {kNaN, kNaN};
  std::sort(s.begin(), s.end());
  // The same nearest-rank-with-interpolation convention as a linear percentile.
  const double pos = 0.99 * static_cast<double>(s.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, s.size() - 1);
  const double p99 = s[lo] + (pos - static_cast<double>(lo)) * (s[hi] - s[lo]);
  return {p99 / 1000.0, s.back() / 1000.0};
}

std::vector<TableRow> table1Rows(const RunData& run) {
  std::vector<TableRow> rows;
  auto group = [&](const PaperPhase& first, const PaperPhase& second, const char* overall_label,
                   const double* paper_overall) {
    const PhaseTiming* p = findPhase(run, first.name);
    const PhaseTiming* q = findPhase(run, second.name);
    for (const auto& [phase, paper] : {std::pair{p, &first}, std::pair{q, &second}}) {
      if (phase) {
        rows.push_back({paper->label, phase->mean_us / 1000.0, phase->p99_us / 1000.0,
                        phase->max_us / 1000.0, paper->avg_ms, paper->max_ms, false});
      }
    }
    if (p && q) {
      const auto [p99, max] = overallTail(run, first.name, second.name);
      rows.push_back({overall_label, (p->mean_us + q->mean_us) / 1000.0, p99, max, paper_overall[0],
                      paper_overall[1], true});
    }
  };
  group(kPaperPhases[0], kPaperPhases[1], "MHE overall", kPaperMheOverall);
  group(kPaperPhases[2], kPaperPhases[3], "NMPC overall", kPaperNmpcOverall);
  return rows;
}

// Three significant digits without an exponent: 0.0454, 4.21, 42.1, 421; a dash for unknown.
std::string ms(double v) {
  if (!std::isfinite(v)) return "\u2013";
  if (v == 0.0) return "0";
  const int decimals = std::max(0, 2 - static_cast<int>(std::floor(std::log10(std::abs(v)))));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// The paper's numbers as it prints them: two decimals.
std::string paperMs(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string versionOf(const RunData& run) {
  return run.version.empty() ? std::string("fieldtrack (version unknown)") : run.version;
}

std::string runOf(const RunData& run) {
  std::string s = std::to_string(run.samples.rows()) + " samples";
  if (!run.estimator.empty()) s += ", estimator " + run.estimator;
  if (!run.controller.empty()) s += ", controller " + run.controller;
  return s;
}

std::string provenance(const RunData& run) { return versionOf(run) + ", " + runOf(run); }

RunFigure table1Figure(const RunData& run) {
  const std::vector<TableRow> rows = table1Rows(run);
  constexpr double kRowMm = 4.6, kTopMm = 3.0;
  // Columns: the phase, then ours (mean, p99, max), then the paper's (average, max); right edges.
  constexpr double kPhaseX = 2.0;
  constexpr double kCols[] = {45.0, 57.0, 67.5, 78.5, 86.5};
  const double n = static_cast<double>(rows.size());
  const double height = kTopMm + 2.0 * kRowMm + std::max(1.0, n) * kRowMm + 11.5;
  RunFigure f{"table1", "Table 1: solver phase timings", Figure(kWidthMm, height), {}};

  auto text = [&](double x, double y, const std::string& s, plot::HAlign h, bool bold = false,
                  double size = 8.0) {
    plot::TextItem t;
    t.x_mm = x, t.y_mm = y, t.text = s, t.halign = h, t.valign = plot::VAlign::kBaseline;
    t.font = plot::Font{size, bold};
    f.figure.addText(t);
  };
  auto rule = [&](double x0, double x1, double y, double w) {
    f.figure.addRule(plot::RuleItem{x0, y, x1, y, w, plot::okabe_ito::kBlack});
  };
  using plot::HAlign;
  const double base = kTopMm + 0.72 * kRowMm;
  rule(1.0, kWidthMm - 1.0, kTopMm - 0.6, 0.8);
  text(0.5 * (kCols[0] - 9.0 + kCols[2]), base, "fieldtrack (ms)", HAlign::kCenter, true);
  text(0.5 * (kCols[3] - 8.0 + kCols[4]), base, "paper (ms)", HAlign::kCenter, true);
  rule(kCols[0] - 10.0, kCols[2] + 0.5, kTopMm + kRowMm, 0.4);
  rule(kCols[3] - 9.0, kCols[4] + 0.5, kTopMm + kRowMm, 0.4);
  const double base2 = base + kRowMm;
  text(kPhaseX, base2, "Phase", HAlign::kLeft, true);
  const char* heads[] = {"mean", "p99", "max", "avg.", "max"};
  for (int c = 0; c < 5; ++c) text(kCols[c], base2, heads[c], HAlign::kRight, true);
  rule(1.0, kWidthMm - 1.0, kTopMm + 2.0 * kRowMm + 0.4, 0.4);
  double y = base2 + kRowMm + 0.4;
  for (const TableRow& r : rows) {
    text(kPhaseX + (r.overall ? 2.0 : 0.0), y, r.label, HAlign::kLeft, r.overall);
    const double v[] = {r.mean_ms, r.p99_ms, r.max_ms, r.paper_avg_ms, r.paper_max_ms};
    for (int c = 0; c < 5; ++c) {
      text(kCols[c], y, c < 3 ? ms(v[c]) : paperMs(v[c]), HAlign::kRight, false, 7.5);
    }
    y += kRowMm;
  }
  if (rows.empty()) {
    text(kPhaseX, y, "no solver phases recorded (estimator and controller without phases)",
         HAlign::kLeft, false, 7.5);
    y += kRowMm;
  }
  rule(1.0, kWidthMm - 1.0, y - kRowMm + 1.6, 0.8);
  text(kPhaseX, y + 1.8, "ours: " + versionOf(run), HAlign::kLeft, false, 6.5);
  text(kPhaseX, y + 4.4, "run: " + runOf(run), HAlign::kLeft, false, 6.5);
  text(kPhaseX, y + 7.0, "paper: NI PXI-8110 real-time controller, 2.26 GHz Core 2 Quad Q9100",
       HAlign::kLeft, false, 6.5);

  std::vector<std::string> labels;
  std::vector<double> mean, p99, max, pavg, pmax;
  for (const TableRow& r : rows) {
    labels.push_back(r.label);
    mean.push_back(r.mean_ms), p99.push_back(r.p99_ms), max.push_back(r.max_ms);
    pavg.push_back(r.paper_avg_ms), pmax.push_back(r.paper_max_ms);
  }
  f.data = {{"phase", {}, labels}, {"mean_ms", mean, {}},      {"p99_ms", p99, {}},
            {"max_ms", max, {}},   {"paper_avg_ms", pavg, {}}, {"paper_max_ms", pmax, {}}};
  return f;
}

}  // namespace

std::vector<RunFigure> buildRunFigures(const RunData& run) {
  std::vector<RunFigure> figures;
  figures.push_back(fig5Paths(run));
  figures.push_back(fig6Inputs(run));
  figures.push_back(fig7Estimates(run));
  figures.push_back(fig8Error(run));
  figures.push_back(table1Figure(run));
  return figures;
}

std::string table1Markdown(const RunData& run) {
  std::string s =
      "# Table 1: solver phase timings\n\n"
      "| Phase | mean (ms) | p99 (ms) | max (ms) | paper avg. (ms) | paper max (ms) |\n"
      "|:--|--:|--:|--:|--:|--:|\n";
  const std::vector<TableRow> rows = table1Rows(run);
  for (const TableRow& r : rows) {
    const std::string b = r.overall ? "**" : "";
    s += "| " + b + r.label + b + " | " + ms(r.mean_ms) + " | " + ms(r.p99_ms) + " | " +
         ms(r.max_ms) + " | " + paperMs(r.paper_avg_ms) + " | " + paperMs(r.paper_max_ms) + " |\n";
  }
  if (rows.empty()) s += "| (no solver phases recorded) | | | | | |\n";
  s += "\nOurs: " + provenance(run) +
       "; wall-clock times of each phase per 0.2 s sample. Paper (Kraus et al. 2013, Table 1): "
       "auto-generated code on an NI PXI-8110 real-time controller (2.26 GHz Intel Core 2 Quad "
       "Q9100). Overall = the two phases of one solver per sample.\n";
  return s;
}

void writeRunFigures(const std::string& run_dir) {
  const RunData run = loadRunData(run_dir);
  const fs::path out = fs::path(run_dir) / "figures";
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error(out.string() + ": cannot create the folder: " + ec.message());
  for (const RunFigure& f : buildRunFigures(run)) {
    const std::string stem = (out / f.name).string();
    f.figure.save(stem, plot::kDefaultDpi, f.title);
    writeCsv(stem + ".csv", f.data);
  }
  writeFileAtomically((out / "table1.md").string(), table1Markdown(run));
}

}  // namespace ft
