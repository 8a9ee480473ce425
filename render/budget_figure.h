#pragma once
// The error budget's figure (experiments/budget.h): per row, the error it removes, the median
// paired difference baseline - row with its 95 % bootstrap interval, as horizontal bars, strips
// and headland turns side by side. A row not applicable is named, with "n/a" and no bar.
// Written as PATH.png, PATH.svg and PATH.pdf (plot.h).

#include <string>
#include <vector>

namespace ft {

/// One bar and its interval [m]; NaN draws nothing.
struct BudgetBar {
  double value_m = 0.0, lo_m = 0.0, hi_m = 0.0;
};

struct BudgetFigureRow {
  std::string name;
  bool applicable = true;
  BudgetBar strips, headlands;
};

/// Writes the figure of `rows` (top to bottom) to PATH.{png,svg,pdf}; the baselines' medians
/// [m] and the seed count go into the panel titles.
void writeBudgetFigure(const std::string& path_without_extension,
                       const std::vector<BudgetFigureRow>& rows, double baseline_strips_m,
                       double baseline_headlands_m, int seeds);

}  // namespace ft
