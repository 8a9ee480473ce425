#include "render/plot.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "engine/file_io.h"

namespace ft::plot {
namespace {

// DejaVu Sans: capital height 1493 and descender 483 font units of 2048 per em.
constexpr double kCapHeightEm = 1493.0 / 2048.0;
constexpr double kDescentEm = 483.0 / 2048.0;

// The furniture of every axes, in points, sized for 8 pt text at print size.
constexpr double kFrameWidth_pt = 0.6;
constexpr double kTickLength_pt = 2.5;
constexpr double kTickLabelGap_pt = 2.0;
constexpr double kAxisLabelGap_pt = 3.0;
constexpr double kGridWidth_pt = 0.35;
constexpr Colour kGridColour{0.86, 0.86, 0.86};
constexpr double kTickSize_pt = 8.0;
constexpr double kLabelSize_pt = 8.5;
constexpr double kPanelLabelSize_pt = 9.0;
constexpr double kLegendSize_pt = 8.0;
constexpr double kLegendRow_pt = 9.5;
constexpr double kLegendSample_pt = 12.0;
constexpr double kLegendInset_pt = 3.0;

struct Unhinted {
  cairo_font_options_t* o = cairo_font_options_create();
  Unhinted() {
    cairo_font_options_set_hint_metrics(o, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(o, CAIRO_HINT_STYLE_NONE);
  }
  ~Unhinted() { cairo_font_options_destroy(o); }
  Unhinted(const Unhinted&) = delete;
  Unhinted& operator=(const Unhinted&) = delete;
};

void setColour(cairo_t* cr, Colour c, double opacity = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, opacity);
}

void setDash(cairo_t* cr, Dash d, double width_pt) {
  // Patterns scale gently with the line width so that thick and thin lines read alike.
  const double s = std::max(1.0, width_pt);
  switch (d) {
    case Dash::kSolid:
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      return;
    case Dash::kDashed: {
      const double p[] = {4.0 * s, 2.5 * s};
      cairo_set_dash(cr, p, 2, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      return;
    }
    case Dash::kDotted: {
      const double p[] = {0.0, 2.0 * s};
      cairo_set_dash(cr, p, 2, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      return;
    }
    case Dash::kDashDot: {
      const double p[] = {4.0 * s, 1.8 * s, 0.0, 1.8 * s};
      cairo_set_dash(cr, p, 4, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      return;
    }
  }
}

void drawMarker(cairo_t* cr, double x, double y, const SeriesStyle& s) {
  const double r = 0.5 * s.marker_size_pt;
  bool strokes_only = false;
  switch (s.marker) {
    case Marker::kNone:
      return;
    case Marker::kCircle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0.0, 2.0 * M_PI);
      break;
    case Marker::kSquare:
      cairo_rectangle(cr, x - r, y - r, 2.0 * r, 2.0 * r);
      break;
    case Marker::kDiamond:
      cairo_move_to(cr, x, y - 1.2 * r);
      cairo_line_to(cr, x + 1.2 * r, y);
      cairo_line_to(cr, x, y + 1.2 * r);
      cairo_line_to(cr, x - 1.2 * r, y);
      cairo_close_path(cr);
      break;
    case Marker::kTriangle:
      cairo_move_to(cr, x, y - 1.15 * r);
      cairo_line_to(cr, x + r, y + 0.58 * r);
      cairo_line_to(cr, x - r, y + 0.58 * r);
      cairo_close_path(cr);
      break;
    case Marker::kCross:
      cairo_move_to(cr, x - r, y - r);
      cairo_line_to(cr, x + r, y + r);
      cairo_move_to(cr, x - r, y + r);
      cairo_line_to(cr, x + r, y - r);
      strokes_only = true;
      break;
    case Marker::kPlus:
      cairo_move_to(cr, x - r, y);
      cairo_line_to(cr, x + r, y);
      cairo_move_to(cr, x, y - r);
      cairo_line_to(cr, x, y + r);
      strokes_only = true;
      break;
  }
  if (s.marker_filled && !strokes_only) {
    cairo_fill(cr);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_line_width(cr, strokes_only ? std::max(0.6, 0.22 * s.marker_size_pt) : 0.6);
    cairo_stroke(cr);
  }
}

// The legend sample of a series: a short line with its dash and a marker in the middle.
void drawSample(cairo_t* cr, double x, double y, const SeriesStyle& s) {
  setColour(cr, s.colour, s.opacity);
  if (s.width_pt > 0.0) {
    cairo_set_line_width(cr, s.width_pt);
    setDash(cr, s.dash, s.width_pt);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + kLegendSample_pt, y);
    cairo_stroke(cr);
  }
  drawMarker(cr, x + 0.5 * kLegendSample_pt, y, s);
}

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0.0); }

void padRange(double& lo, double& hi, double fraction, bool log) {
  if (log) {
    double a = std::log10(lo), b = std::log10(hi);
    if (b - a < 1e-12) a -= 0.5, b += 0.5;
    const double d = fraction * (b - a);
    lo = std::pow(10.0, a - d);
    hi = std::pow(10.0, b + d);
    return;
  }
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double half = 0.5 * std::max(1.0, std::abs(lo) * 0.1);
    lo -= half;
    hi += half;
    return;
  }
  const double d = fraction * (hi - lo);
  lo -= d;
  hi += d;
}

}  // namespace

// --- Scale -------------------------------------------------------------------------------------

Scale::Scale(double data_lo, double data_hi, double pt_lo, double pt_hi, bool log)
    : data_lo_(data_lo), data_hi_(data_hi), pt_lo_(pt_lo), pt_hi_(pt_hi), log_(log) {
  if (!std::isfinite(data_lo) || !std::isfinite(data_hi) || !(data_hi > data_lo)) {
    throw std::invalid_argument("Scale: expected finite limits lo < hi, found [" +
                                std::to_string(data_lo) + ", " + std::to_string(data_hi) + "]");
  }
  if (log && !(data_lo > 0.0)) {
    throw std::invalid_argument("Scale: a logarithmic axis needs lo > 0, found " +
                                std::to_string(data_lo));
  }
}

double Scale::toPoint(double v) const {
  const double f =
      log_ ? (std::log10(v) - std::log10(data_lo_)) / (std::log10(data_hi_) - std::log10(data_lo_))
           : (v - data_lo_) / (data_hi_ - data_lo_);
  return pt_lo_ + f * (pt_hi_ - pt_lo_);
}

double Scale::toData(double pt) const {
  const double f = (pt - pt_lo_) / (pt_hi_ - pt_lo_);
  if (log_) {
    return std::pow(10.0, std::log10(data_lo_) + f * (std::log10(data_hi_) - std::log10(data_lo_)));
  }
  return data_lo_ + f * (data_hi_ - data_lo_);
}

// --- ticks -------------------------------------------------------------------------------------

double niceStep(double lo, double hi, int target) {
  if (target < 1) throw std::invalid_argument("niceStep: expected target >= 1");
  double range = std::abs(hi - lo);
  if (!(range > 0.0) || !std::isfinite(range)) range = std::max(1.0, std::abs(lo));
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw * (1.0 - 1e-9)) return m * mag;
  }
  return 10.0 * mag;
}

std::vector<double> niceTicks(double lo, double hi, int target) {
  if (hi < lo) std::swap(lo, hi);
  const double step = niceStep(lo, hi, target);
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  std::vector<double> ticks;
  for (double k = k0; k <= k1; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return ticks;
}

std::vector<double> logTicks(double lo, double hi) {
  if (!(lo > 0.0) || !(hi > lo)) throw std::invalid_argument("logTicks: expected 0 < lo < hi");
  const int e0 = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
  const int e1 = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
  std::vector<double> ticks;
  if (e1 - e0 >= 1) {
    for (int e = e0; e <= e1; ++e) ticks.push_back(std::pow(10.0, e));
    return ticks;
  }
  for (int e = e0 - 1; e <= e1; ++e) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9)) ticks.push_back(v);
    }
  }
  return ticks;
}

void niceBounds(double& lo, double& hi, int target) {
  const double step = niceStep(lo, hi, target);
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

std::string formatTick(double value, double step) {
  step = std::abs(step);
  if (std::abs(value) < 1e-9 * step) value = 0.0;
  const int decimals =
      step > 0.0 ? std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9))) : 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(value));
  std::string s = buf;
  if (value < 0.0) s = "\u2212" + s;
  return s;
}

// --- text --------------------------------------------------------------------------------------

void setFont(cairo_t* cr, const Font& f) {
  static const Unhinted unhinted;
  cairo_select_font_face(cr, f.family.c_str(),
                         f.italic ? CAIRO_FONT_SLANT_ITALIC : CAIRO_FONT_SLANT_NORMAL,
                         f.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, f.size_pt);
  cairo_set_font_options(cr, unhinted.o);
}

double textWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

void drawText(cairo_t* cr, double x, double y, const std::string& text, HAlign h, VAlign v,
              double angle_rad) {
  cairo_matrix_t font_matrix;
  cairo_get_font_matrix(cr, &font_matrix);
  const double em = std::hypot(font_matrix.xx, font_matrix.yx);  // the font size
  const double w = textWidth(cr, text);
  double dx = 0.0, dy = 0.0;
  if (h == HAlign::kCenter) dx = -0.5 * w;
  if (h == HAlign::kRight) dx = -w;
  if (v == VAlign::kTop) dy = kCapHeightEm * em;
  if (v == VAlign::kMiddle) dy = 0.5 * kCapHeightEm * em;
  if (v == VAlign::kBottom) dy = -kDescentEm * em;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle_rad);
  cairo_move_to(cr, dx, dy);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  cairo_restore(cr);
}

// --- Axes --------------------------------------------------------------------------------------

Axes::Axes(double left_mm, double top_mm, double width_mm, double height_mm)
    : area_{mmToPt(left_mm), mmToPt(top_mm), mmToPt(width_mm), mmToPt(height_mm)} {}

void Axes::series(const std::vector<double>& x, const std::vector<double>& y,
                  const SeriesStyle& style, const std::string& label) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("Axes::series '" + label + "': expected as many x as y, found " +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()));
  }
  // A series with values but no finite point (the truth of a replayed log) would only add an
  // empty legend entry: it is left out.
  bool drawable = x.empty();
  for (std::size_t i = 0; i < x.size() && !drawable; ++i) {
    drawable = std::isfinite(x[i]) && std::isfinite(y[i]);
  }
  if (drawable) series_.push_back(Series{x, y, style, label, Series::kData});
}

void Axes::hline(double y, const SeriesStyle& style, const std::string& label) {
  series_.push_back(Series{{}, {y}, style, label, Series::kHLine});
}

void Axes::vline(double x, const SeriesStyle& style, const std::string& label) {
  series_.push_back(Series{{x}, {}, style, label, Series::kVLine});
}

void Axes::legendEntry(const SeriesStyle& style, const std::string& label) {
  series_.push_back(Series{{}, {}, style, label, Series::kLegendOnly});
}

void Axes::annotate(double x, double y, const std::string& text, HAlign h, VAlign v, double dx_pt,
                    double dy_pt, const Font& font, Colour colour) {
  notes_.push_back(Note{x, y, text, h, v, dx_pt, dy_pt, font, colour});
}

void Axes::xspan(double x0, double x1, Colour fill, double opacity, const std::string& label) {
  spans_.push_back(Span{std::min(x0, x1), std::max(x0, x1), fill, opacity, label});
}

void Axes::resolveLimits(double& x_lo, double& x_hi, double& y_lo, double& y_hi) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double ax = kInf, bx = -kInf, ay = kInf, by = -kInf;
  for (const Series& s : series_) {
    if (s.kind == Series::kHLine && usable(s.y[0], y_log_)) {
      ay = std::min(ay, s.y[0]), by = std::max(by, s.y[0]);
    }
    if (s.kind == Series::kVLine && usable(s.x[0], x_log_)) {
      ax = std::min(ax, s.x[0]), bx = std::max(bx, s.x[0]);
    }
    if (s.kind != Series::kData) continue;
    // Only points that are drawn count.
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], x_log_) || !usable(s.y[i], y_log_)) continue;
      ax = std::min(ax, s.x[i]), bx = std::max(bx, s.x[i]);
      ay = std::min(ay, s.y[i]), by = std::max(by, s.y[i]);
    }
  }
  if (!(ax <= bx)) ax = x_log_ ? 1.0 : 0.0, bx = x_log_ ? 10.0 : 1.0;
  if (!(ay <= by)) ay = y_log_ ? 1.0 : 0.0, by = y_log_ ? 10.0 : 1.0;
  if (x_fixed_) {
    ax = x_lo_, bx = x_hi_;
  } else {
    padRange(ax, bx, pad_fraction_, x_log_);
  }
  if (y_fixed_) {
    ay = y_lo_, by = y_hi_;
  } else {
    padRange(ay, by, pad_fraction_, y_log_);
  }
  if (equal_aspect_ && !x_log_ && !y_log_) {
    const double ux = area_.w / (bx - ax), uy = area_.h / (by - ay);
    const double u = std::min(ux, uy);
    const double cx = 0.5 * (ax + bx), cy = 0.5 * (ay + by);
    const double hx = 0.5 * area_.w / u, hy = 0.5 * area_.h / u;
    ax = cx - hx, bx = cx + hx, ay = cy - hy, by = cy + hy;
  }
  x_lo = ax, x_hi = bx, y_lo = ay, y_hi = by;
}

Scale Axes::xScale() const {
  double a, b, c, d;
  resolveLimits(a, b, c, d);
  return Scale(a, b, area_.x, area_.x + area_.w, x_log_);
}

Scale Axes::yScale() const {
  double a, b, c, d;
  resolveLimits(a, b, c, d);
  return Scale(c, d, area_.y + area_.h, area_.y, y_log_);
}

void Axes::drawTicks(cairo_t* cr, const Scale& sx, const Scale& sy) const {
  const std::vector<double> xt = x_log_ ? logTicks(sx.dataLo(), sx.dataHi())
                                        : niceTicks(sx.dataLo(), sx.dataHi(), x_tick_target_);
  const std::vector<double> yt = y_log_ ? logTicks(sy.dataLo(), sy.dataHi())
                                        : niceTicks(sy.dataLo(), sy.dataHi(), y_tick_target_);
  const double x_step = niceStep(sx.dataLo(), sx.dataHi(), x_tick_target_);
  const double y_step = niceStep(sy.dataLo(), sy.dataHi(), y_tick_target_);
  const double bottom = area_.y + area_.h, left = area_.x;

  if (grid_) {
    cairo_save(cr);
    setColour(cr, kGridColour);
    cairo_set_line_width(cr, kGridWidth_pt);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    for (const double v : xt) {
      cairo_move_to(cr, sx.toPoint(v), area_.y);
      cairo_line_to(cr, sx.toPoint(v), bottom);
    }
    for (const double v : yt) {
      cairo_move_to(cr, left, sy.toPoint(v));
      cairo_line_to(cr, left + area_.w, sy.toPoint(v));
    }
    cairo_stroke(cr);
    cairo_restore(cr);
  }

  setColour(cr, okabe_ito::kBlack);
  cairo_set_line_width(cr, kFrameWidth_pt);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const double v : xt) {
    cairo_move_to(cr, sx.toPoint(v), bottom);
    cairo_line_to(cr, sx.toPoint(v), bottom + kTickLength_pt);
  }
  for (const double v : yt) {
    cairo_move_to(cr, left, sy.toPoint(v));
    cairo_line_to(cr, left - kTickLength_pt, sy.toPoint(v));
  }
  cairo_stroke(cr);

  setFont(cr, Font{kTickSize_pt});
  if (x_tick_labels_) {
    for (const double v : xt) {
      drawText(cr, sx.toPoint(v), bottom + kTickLength_pt + kTickLabelGap_pt,
               formatTick(v, x_log_ ? v : x_step), HAlign::kCenter, VAlign::kTop);
    }
  }
  double y_label_width = 0.0;
  for (const double v : y_tick_labels_ ? yt : std::vector<double>{}) {
    const std::string s = formatTick(v, y_log_ ? v : y_step);
    y_label_width = std::max(y_label_width, textWidth(cr, s));
    drawText(cr, left - kTickLength_pt - kTickLabelGap_pt, sy.toPoint(v), s, HAlign::kRight,
             VAlign::kMiddle);
  }

  setFont(cr, Font{kLabelSize_pt});
  if (!x_label_.empty() && x_tick_labels_) {
    const double y = bottom + kTickLength_pt + kTickLabelGap_pt + kCapHeightEm * kTickSize_pt +
                     kAxisLabelGap_pt + 0.5;
    drawText(cr, left + 0.5 * area_.w, y, x_label_, HAlign::kCenter, VAlign::kTop);
  }
  if (!y_label_.empty()) {
    const double x = left - kTickLength_pt - kTickLabelGap_pt - y_label_width - kAxisLabelGap_pt;
    drawText(cr, x, area_.y + 0.5 * area_.h, y_label_, HAlign::kCenter, VAlign::kBottom,
             -0.5 * M_PI);
  }
  if (!panel_label_.empty()) {
    setFont(cr, Font{kPanelLabelSize_pt, true});
    const double x = left - kTickLength_pt - kTickLabelGap_pt - y_label_width - kAxisLabelGap_pt -
                     kDescentEm * kLabelSize_pt - 0.9 * kLabelSize_pt;
    drawText(cr, x, area_.y - 3.0, panel_label_, HAlign::kLeft, VAlign::kBaseline);
  }
}

void Axes::drawLegend(cairo_t* cr) const {
  if (legend_ == LegendPlace::kNone) return;
  struct Entry {
    const SeriesStyle* style = nullptr;
    const Span* span = nullptr;
    std::string label;
  };
  std::vector<Entry> entries;
  for (const Span& s : spans_) {
    if (s.label.empty()) continue;
    bool seen = false;
    for (const Entry& e : entries) seen = seen || e.label == s.label;
    if (!seen) entries.push_back(Entry{nullptr, &s, s.label});
  }
  for (const Series& s : series_) {
    if (!s.label.empty()) entries.push_back(Entry{&s.style, nullptr, s.label});
  }
  if (entries.empty()) return;

  setFont(cr, Font{kLegendSize_pt});
  constexpr double kGap = 2.5, kColumnGap = 5.0;
  // As many of the requested columns as fit across the plot area; the rest wrap into rows.
  int cols = std::max(1, std::min<int>(legend_columns_, static_cast<int>(entries.size())));
  std::vector<double> col_w;
  double width = 0.0;
  for (;; --cols) {
    col_w.assign(cols, 0.0);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const double w = kLegendSample_pt + kGap + textWidth(cr, entries[i].label);
      col_w[i % cols] = std::max(col_w[i % cols], w);
    }
    width = kColumnGap * (cols - 1);
    for (const double w : col_w) width += w;
    if (cols == 1 || width <= area_.w - 2.0 * kLegendInset_pt) break;
  }
  const int rows = (static_cast<int>(entries.size()) + cols - 1) / cols;
  const double height = rows * kLegendRow_pt;

  const bool above = legend_ == LegendPlace::kAbove;
  const double pad = above ? 0.0 : 2.5;
  const bool right = legend_ == LegendPlace::kUpperRight || legend_ == LegendPlace::kLowerRight ||
                     legend_ == LegendPlace::kAbove;
  const bool top = legend_ == LegendPlace::kUpperLeft || legend_ == LegendPlace::kUpperRight;
  double x0 =
      right ? area_.x + area_.w - kLegendInset_pt - width - pad : area_.x + kLegendInset_pt + pad;
  double y0 =
      top ? area_.y + kLegendInset_pt + pad : area_.y + area_.h - kLegendInset_pt - height - pad;
  if (above) {
    x0 = area_.x + area_.w - width;
    y0 = area_.y - 1.5 - height;
  } else {
    cairo_rectangle(cr, x0 - pad, y0 - pad, width + 2.0 * pad, height + 2.0 * pad);
    setColour(cr, kWhite, 0.88);
    cairo_fill_preserve(cr);
    setColour(cr, Colour{0.75, 0.75, 0.75});
    cairo_set_line_width(cr, 0.4);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_stroke(cr);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int c = static_cast<int>(i) % cols, r = static_cast<int>(i) / cols;
    double x = x0;
    for (int k = 0; k < c; ++k) x += col_w[k] + kColumnGap;
    const double y = y0 + (r + 0.5) * kLegendRow_pt;
    if (entries[i].span) {
      setColour(cr, entries[i].span->fill, entries[i].span->opacity);
      cairo_rectangle(cr, x + 1.0, y - 3.0, kLegendSample_pt - 2.0, 6.0);
      cairo_fill(cr);
    } else {
      drawSample(cr, x, y, *entries[i].style);
    }
    setColour(cr, okabe_ito::kBlack);
    setFont(cr, Font{kLegendSize_pt});
    drawText(cr, x + kLegendSample_pt + kGap, y, entries[i].label, HAlign::kLeft, VAlign::kMiddle);
  }
}

void Axes::draw(cairo_t* cr) const {
  const Scale sx = xScale(), sy = yScale();
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  drawSpans(cr, sx);
  // Grid and ticks under the data; the frame over it.
  drawTicks(cr, sx, sy);
  drawSeries(cr, sx, sy);
  drawFrameAndNotes(cr, sx, sy);
  drawLegend(cr);
  cairo_restore(cr);
}

void Axes::drawSpans(cairo_t* cr, const Scale& sx) const {
  cairo_save(cr);
  cairo_rectangle(cr, area_.x, area_.y, area_.w, area_.h);
  cairo_clip(cr);
  for (const Span& s : spans_) {
    const double a = std::max(sx.dataLo(), s.x0), b = std::min(sx.dataHi(), s.x1);
    if (!(b > a)) continue;
    setColour(cr, s.fill, s.opacity);
    cairo_rectangle(cr, sx.toPoint(a), area_.y, sx.toPoint(b) - sx.toPoint(a), area_.h);
    cairo_fill(cr);
  }
  cairo_restore(cr);
}

void Axes::drawSeries(cairo_t* cr, const Scale& sx, const Scale& sy) const {
  cairo_save(cr);
  cairo_rectangle(cr, area_.x, area_.y, area_.w, area_.h);
  cairo_clip(cr);
  for (const Series& s : series_) {
    setColour(cr, s.style.colour, s.style.opacity);
    if (s.kind == Series::kLegendOnly) continue;
    if (s.kind != Series::kData) {
      drawReferenceLine(cr, s, sx, sy);
    } else {
      drawData(cr, s, sx, sy);
    }
  }
  cairo_restore(cr);
}

/// A horizontal or vertical line across the plot area.
void Axes::drawReferenceLine(cairo_t* cr, const Series& s, const Scale& sx, const Scale& sy) const {
  const SeriesStyle& st = s.style;
  if (st.width_pt <= 0.0) return;
  cairo_set_line_width(cr, st.width_pt);
  setDash(cr, st.dash, st.width_pt);
  if (s.kind == Series::kHLine && usable(s.y[0], y_log_)) {
    cairo_move_to(cr, area_.x, sy.toPoint(s.y[0]));
    cairo_line_to(cr, area_.x + area_.w, sy.toPoint(s.y[0]));
  }
  if (s.kind == Series::kVLine && usable(s.x[0], x_log_)) {
    cairo_move_to(cr, sx.toPoint(s.x[0]), area_.y);
    cairo_line_to(cr, sx.toPoint(s.x[0]), area_.y + area_.h);
  }
  cairo_stroke(cr);
}

/// A data series: its line, broken at unusable points, then its markers.
void Axes::drawData(cairo_t* cr, const Series& s, const Scale& sx, const Scale& sy) const {
  const SeriesStyle& st = s.style;
  if (st.width_pt > 0.0) {
    cairo_set_line_width(cr, st.width_pt);
    setDash(cr, st.dash, st.width_pt);
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], x_log_) || !usable(s.y[i], y_log_)) {
        pen_down = false;
        continue;
      }
      const double px = sx.toPoint(s.x[i]), py = sy.toPoint(s.y[i]);
      if (pen_down) {
        cairo_line_to(cr, px, py);
      } else {
        cairo_move_to(cr, px, py);
        pen_down = true;
      }
    }
    cairo_stroke(cr);
  }
  if (st.marker != Marker::kNone) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], x_log_) || !usable(s.y[i], y_log_)) continue;
      drawMarker(cr, sx.toPoint(s.x[i]), sy.toPoint(s.y[i]), st);
    }
  }
}

void Axes::drawFrameAndNotes(cairo_t* cr, const Scale& sx, const Scale& sy) const {
  setColour(cr, okabe_ito::kBlack);
  cairo_set_line_width(cr, kFrameWidth_pt);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_rectangle(cr, area_.x, area_.y, area_.w, area_.h);
  cairo_stroke(cr);

  for (const Note& n : notes_) {
    if (!usable(n.x, x_log_) || !usable(n.y, y_log_)) continue;
    setColour(cr, n.colour);
    setFont(cr, n.font);
    drawText(cr, sx.toPoint(n.x) + n.dx_pt, sy.toPoint(n.y) + n.dy_pt, n.text, n.h, n.v);
  }
}

// --- Figure ------------------------------------------------------------------------------------

Figure::Figure(double width_mm, double height_mm) : width_mm_(width_mm), height_mm_(height_mm) {
  if (!(width_mm > 0.0) || !(height_mm > 0.0)) {
    throw std::invalid_argument("Figure: expected a positive size, found " +
                                std::to_string(width_mm) + " x " + std::to_string(height_mm) +
                                " mm");
  }
}

Axes& Figure::addAxes(double left_mm, double top_mm, double width_mm, double height_mm) {
  axes_.emplace_back(left_mm, top_mm, width_mm, height_mm);
  return axes_.back();
}

int Figure::pixelWidth(double dpi) const {
  return static_cast<int>(std::lround(width_mm_ / 25.4 * dpi));
}

int Figure::pixelHeight(double dpi) const {
  return static_cast<int>(std::lround(height_mm_ / 25.4 * dpi));
}

void Figure::draw(cairo_t* cr) const {
  cairo_save(cr);
  setColour(cr, kWhite);
  cairo_rectangle(cr, 0.0, 0.0, mmToPt(width_mm_), mmToPt(height_mm_));
  cairo_fill(cr);
  for (const Axes& a : axes_) a.draw(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const RuleItem& r : rules_) {
    setColour(cr, r.colour);
    cairo_set_line_width(cr, r.width_pt);
    cairo_move_to(cr, mmToPt(r.x0_mm), mmToPt(r.y0_mm));
    cairo_line_to(cr, mmToPt(r.x1_mm), mmToPt(r.y1_mm));
    cairo_stroke(cr);
  }
  for (const TextItem& t : texts_) {
    setColour(cr, t.colour);
    setFont(cr, t.font);
    drawText(cr, mmToPt(t.x_mm), mmToPt(t.y_mm), t.text, t.halign, t.valign);
  }
  cairo_restore(cr);
}

namespace {

void check(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(path + ": Cairo failed: " + cairo_status_to_string(status));
  }
}

// Cairo's stream sink: every file is drawn into memory and then written whole, atomically
// (engine/file_io.h), so a full disk leaves the previous file and says so.
cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// Draws the figure onto a vector surface, finishes it and checks every step.
void drawVector(const Figure& f, cairo_surface_t* surface, const std::string& path) {
  check(cairo_surface_status(surface), path);
  cairo_t* cr = cairo_create(surface);
  f.draw(cr);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t finished = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(drawn, path);
  check(finished, path);
}

}  // namespace

void Figure::writePng(const std::string& path, double dpi) const {
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, pixelWidth(dpi), pixelHeight(dpi));
  check(cairo_surface_status(surface), path);
  cairo_t* cr = cairo_create(surface);
  setColour(cr, kWhite);
  cairo_paint(cr);  // the rounding of the pixel size may leave a sliver beyond the page
  cairo_scale(cr, dpi / 72.0, dpi / 72.0);
  draw(cr);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  std::string bytes;
  const cairo_status_t written =
      drawn == CAIRO_STATUS_SUCCESS
          ? cairo_surface_write_to_png_stream(surface, appendToString, &bytes)
          : drawn;
  cairo_surface_destroy(surface);
  check(written, path);
  writeFileAtomically(path, bytes);
}

void Figure::writeSvg(const std::string& path) const {
  std::string bytes;
  cairo_surface_t* s = cairo_svg_surface_create_for_stream(appendToString, &bytes,
                                                           mmToPt(width_mm_), mmToPt(height_mm_));
  drawVector(*this, s, path);
  writeFileAtomically(path, bytes);
}

void Figure::writePdf(const std::string& path, const std::string& title) const {
  std::string bytes;
  cairo_surface_t* s = cairo_pdf_surface_create_for_stream(appendToString, &bytes,
                                                           mmToPt(width_mm_), mmToPt(height_mm_));
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "fieldtrack");
    if (!title.empty()) cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_TITLE, title.c_str());
  }
  drawVector(*this, s, path);
  writeFileAtomically(path, bytes);
}

void Figure::save(const std::string& path_without_extension, double dpi,
                  const std::string& title) const {
  writePng(path_without_extension + ".png", dpi);
  writeSvg(path_without_extension + ".svg");
  writePdf(path_without_extension + ".pdf", title);
}

}  // namespace ft::plot
