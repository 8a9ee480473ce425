#include "render/budget_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/plot.h"

namespace ft {
namespace {

using plot::SeriesStyle;

constexpr double kWidthMm = 180.0;
constexpr double kRowMm = 6.0;
constexpr double kNamesMm = 30.0;  ///< the column of row names left of the first panel
constexpr double kBarWidthPt = 9.0;

std::string title(double strips_m, double headlands_m, int seeds) {
  char b[160];
  std::snprintf(
      b, sizeof b,
      "Error each source adds, %d seed%s (baseline: strips %.3f m, headland turns %.3f m)", seeds,
      seeds == 1 ? "" : "s", strips_m, headlands_m);
  return b;
}

}  // namespace

void writeBudgetFigure(const std::string& path_without_extension,
                       const std::vector<BudgetFigureRow>& rows, double baseline_strips_m,
                       double baseline_headlands_m, int seeds) {
  const double n = static_cast<double>(std::max<std::size_t>(rows.size(), 1));
  const double top = 12.0, height = kRowMm * n, gap = 10.0;
  plot::Figure fig(kWidthMm, top + height + 14.0);
  const double panel_w = (kWidthMm - kNamesMm - gap - 6.0) / 2.0;
  for (int p = 0; p < 2; ++p) {
    plot::Axes& ax = fig.addAxes(kNamesMm + p * (panel_w + gap), top, panel_w, height);
    ax.setYLimits(0.5, n + 0.5);
    ax.setYTickLabels(false);
    ax.setTickTarget(5, static_cast<int>(n) + 1);
    ax.setXLabel(p == 0 ? "strips: baseline − row (m)" : "headland turns: baseline − row (m)");
    ax.vline(0.0, SeriesStyle{plot::okabe_ito::kBlack, 0.6});
    double lo = 0.0, hi = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const BudgetBar& b = p == 0 ? rows[i].strips : rows[i].headlands;
      const double y = n - static_cast<double>(i);
      if (!rows[i].applicable || !std::isfinite(b.value_m)) {
        ax.annotate(0.0, y, "n/a", plot::HAlign::kLeft, plot::VAlign::kMiddle, 3.0);
        continue;
      }
      const bool floor = rows[i].name == "all";
      ax.series(
          {0.0, b.value_m}, {y, y},
          SeriesStyle{floor ? plot::okabe_ito::kVermillion : plot::okabe_ito::kBlue, kBarWidthPt});
      if (std::isfinite(b.lo_m) && std::isfinite(b.hi_m)) {
        ax.series({b.lo_m, b.hi_m, NAN, b.lo_m, b.lo_m, NAN, b.hi_m, b.hi_m},
                  {y, y, NAN, y - 0.15, y + 0.15, NAN, y - 0.15, y + 0.15},
                  SeriesStyle{plot::okabe_ito::kBlack, 0.8});
        lo = std::min({lo, b.lo_m, b.value_m});
        hi = std::max({hi, b.hi_m, b.value_m});
      }
    }
    if (hi <= lo) hi = lo + 0.01;
    const double pad = 0.05 * (hi - lo);
    ax.setXLimits(lo - pad, hi + pad);
  }
  plot::TextItem heading;
  heading.x_mm = kNamesMm;
  heading.y_mm = top - 5.0;
  heading.text = title(baseline_strips_m, baseline_headlands_m, seeds);
  heading.font = plot::Font{8.0};
  fig.addText(heading);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    plot::TextItem t;
    t.x_mm = kNamesMm - 2.0;
    t.y_mm = top + (static_cast<double>(i) + 0.5) * kRowMm;
    t.text = rows[i].name;
    t.font = plot::Font{7.0};
    t.halign = plot::HAlign::kRight;
    t.valign = plot::VAlign::kMiddle;
    fig.addText(t);
  }
  fig.save(path_without_extension, plot::kDefaultDpi, "Error budget");
}

}  // namespace ft
