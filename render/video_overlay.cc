#include "render/video_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/plot.h"
#include "render/styles.h"

namespace ft {
namespace {

void setColour(cairo_t* cr, const plot::Colour& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void roundedRect(cairo_t* cr, double x, double y, double w, double h, double r) {
  cairo_new_sub_path(cr);
  cairo_arc(cr, x + w - r, y + r, r, -M_PI / 2, 0);
  cairo_arc(cr, x + w - r, y + h - r, r, 0, M_PI / 2);
  cairo_arc(cr, x + r, y + h - r, r, M_PI / 2, M_PI);
  cairo_arc(cr, x + r, y + r, r, M_PI, 3 * M_PI / 2);
  cairo_close_path(cr);
}

}  // namespace

VideoOverlay::VideoOverlay(int width_px, int height_px, const OverlayOptions& options)
    : width_(width_px), height_(height_px), scale_(height_px / 720.0), options_(options) {
  text_.reserve(64);
}

void VideoOverlay::chartArea(double& x, double& y, double& w, double& h) const {
  const double s = scale_;
  w = std::min(560.0 * s, width_ - 120.0 * s);
  h = 120.0 * s;
  x = width_ - w - 24.0 * s;
  y = height_ - h - 40.0 * s;
}

void VideoOverlay::draw(cairo_t* cr, const RunTrack& track, const TrackState& now, double t_s) {
  cairo_save(cr);
  drawPanel(cr, now, t_s);
  drawChart(cr, track, now, t_s);
  cairo_restore(cr);
}

void VideoOverlay::drawPanel(cairo_t* cr, const TrackState& now, double t_s) {
  const double s = scale_;
  const double x = 18 * s, y = 18 * s, w = 250 * s, line = 31 * s;
  setColour(cr, plot::kWhite, 0.78);
  roundedRect(cr, x, y, w, 4 * line + 18 * s, 8 * s);
  cairo_fill(cr);
  char buf[64];
  const char* labels[4] = {"t", "error", "κ\u0302", "μ\u0302"};
  double values[4] = {t_s, now.error_true_m, now.kappa_hat, now.mu_hat};
  const char* formats[4] = {"%.1f s", "%.3f m", "%.3f", "%.3f"};
  for (int i = 0; i < 4; ++i) {
    const double base = y + 9 * s + (i + 0.72) * line;
    plot::setFont(cr, plot::Font{20.0 * s});
    setColour(cr, plot::Colour{0.25, 0.25, 0.25});
    text_ = labels[i];
    plot::drawText(cr, x + 16 * s, base, text_, plot::HAlign::kLeft, plot::VAlign::kBaseline);
    std::snprintf(buf, sizeof buf, formats[i], values[i]);
    text_ = buf;
    plot::setFont(cr, plot::Font{22.0 * s, true});
    setColour(cr, i == 1 ? plot::style::truth().colour : plot::okabe_ito::kBlack);
    plot::drawText(cr, x + w - 16 * s, base, text_, plot::HAlign::kRight, plot::VAlign::kBaseline);
  }
}

namespace {

/// Where the strip chart draws: its plot area [px], the time window and the scales.
struct ChartFrame {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  double t_hi = 0.0, y_hi = 0.0;
  std::size_t first = 0;  ///< the first track sample in the window
  plot::Scale sx, sy;
};

/// One error series of the chart: its recorded values, its value now, its look.
struct ChartSeries {
  const std::vector<double>* v;
  double present;
  plot::SeriesStyle style;
  double width_px;
};

/// The grid, the error and time ticks and the title, on the chart's white panel.
void drawChartAxes(cairo_t* cr, const ChartFrame& f, double s, double window_s, std::string& text) {
  setColour(cr, plot::kWhite, 0.78);
  roundedRect(cr, f.x - 62 * s, f.y - 30 * s, f.w + 74 * s, f.h + 62 * s, 8 * s);
  cairo_fill(cr);
  // Grid and y ticks.
  const double step = plot::niceStep(0.0, f.y_hi, 4);
  char buf[32];
  plot::setFont(cr, plot::Font{14.0 * s});
  cairo_set_line_width(cr, 1.0 * s);
  for (double v = 0.0; v <= f.y_hi + 1e-9 * step; v += step) {
    setColour(cr, plot::kLightGrey);
    cairo_move_to(cr, f.x, f.sy.toPoint(v));
    cairo_line_to(cr, f.x + f.w, f.sy.toPoint(v));
    cairo_stroke(cr);
    setColour(cr, plot::Colour{0.3, 0.3, 0.3});
    text = plot::formatTick(v, step);
    plot::drawText(cr, f.x - 8 * s, f.sy.toPoint(v), text, plot::HAlign::kRight,
                   plot::VAlign::kMiddle);
  }
  // Time ticks every 10 s, labelled relative to now.
  for (double dt = 0.0; dt <= window_s + 1e-9; dt += 10.0) {
    std::snprintf(buf, sizeof buf, dt == 0.0 ? "now" : "\u2212%.0f s", dt);
    text = buf;
    plot::drawText(cr, f.sx.toPoint(f.t_hi - dt), f.y + f.h + 6 * s, text,
                   dt == 0.0 ? plot::HAlign::kRight : plot::HAlign::kCenter, plot::VAlign::kTop);
  }
  setColour(cr, plot::Colour{0.2, 0.2, 0.2});
  plot::setFont(cr, plot::Font{15.0 * s, true});
  text = "tracking error [m]";
  plot::drawText(cr, f.x, f.y - 10 * s, text, plot::HAlign::kLeft, plot::VAlign::kBaseline);
}

/// The series, clipped to the plot area; the present as the last point.
void drawChartSeries(cairo_t* cr, const ChartFrame& f, double s, const RunTrack& track,
                     const TrackState& now, double t_s, const ChartSeries (&series)[2]) {
  cairo_save(cr);
  cairo_rectangle(cr, f.x, f.y - 2 * s, f.w, f.h + 4 * s);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const ChartSeries& sp : series) {
    cairo_set_line_width(cr, sp.width_px * s);
    setColour(cr, sp.style.colour, sp.style.opacity < 1.0 ? 0.7 : 1.0);
    cairo_move_to(cr, f.sx.toPoint(track.t_s[f.first]), f.sy.toPoint((*sp.v)[f.first]));
    for (std::size_t i = f.first + 1; i <= now.k; ++i) {
      cairo_line_to(cr, f.sx.toPoint(track.t_s[i]), f.sy.toPoint((*sp.v)[i]));
    }
    cairo_line_to(cr, f.sx.toPoint(t_s), f.sy.toPoint(sp.present));
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

/// The legend, top right of the chart.
void drawChartLegend(cairo_t* cr, const ChartFrame& f, double s, const ChartSeries (&series)[2],
                     std::string& text) {
  plot::setFont(cr, plot::Font{14.0 * s});
  double lx = f.x + f.w;
  for (int i = 1; i >= 0; --i) {
    text = i == 0 ? "true" : "estimated";
    const double tw = plot::textWidth(cr, text);
    setColour(cr, plot::Colour{0.2, 0.2, 0.2});
    plot::drawText(cr, lx, f.y - 10 * s, text, plot::HAlign::kRight, plot::VAlign::kBaseline);
    lx -= tw + 6 * s;
    setColour(cr, series[i].style.colour);
    cairo_set_line_width(cr, series[i].width_px * s);
    cairo_move_to(cr, lx - 22 * s, f.y - 15 * s);
    cairo_line_to(cr, lx, f.y - 15 * s);
    cairo_stroke(cr);
    lx -= 22 * s + 16 * s;
  }
}

}  // namespace

void VideoOverlay::drawChart(cairo_t* cr, const RunTrack& track, const TrackState& now,
                             double t_s) {
  ChartFrame f;
  chartArea(f.x, f.y, f.w, f.h);
  const double t_lo = t_s - options_.window_s;
  f.t_hi = t_s;
  f.first = track.intervalAt(std::max(t_lo, track.startTime()));
  // The y range: from 0 to the largest error in the window, widened to a nice step (>= 0.1 m).
  double peak = std::max(now.error_true_m, now.error_est_m);
  for (std::size_t i = f.first; i <= now.k; ++i) {
    peak = std::max({peak, track.error_true_m[i], track.error_est_m[i]});
  }
  double y_lo = 0.0;
  f.y_hi = std::max(0.1, peak);
  plot::niceBounds(y_lo, f.y_hi, 4);
  f.sx = plot::Scale(t_lo, f.t_hi, f.x, f.x + f.w);
  f.sy = plot::Scale(0.0, f.y_hi, f.y + f.h, f.y);
  const ChartSeries series[2] = {
      {&track.error_true_m, now.error_true_m, plot::style::truth(), 4.0},
      {&track.error_est_m, now.error_est_m, plot::style::estimate(), 2.0}};
  drawChartAxes(cr, f, scale_, options_.window_s, text_);
  drawChartSeries(cr, f, scale_, track, now, t_s, series);
  drawChartLegend(cr, f, scale_, series, text_);
}

}  // namespace ft
