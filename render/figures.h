#pragma once
// The paper's figures (Kraus et al. 2013, Fig. 5–8 and Table 1) from a recorded run directory
// (docs/design.md, sections 10 and 12). Each figure is drawn once per format, as NAME.png
// (300 dpi), NAME.svg and NAME.pdf, with NAME.csv beside it holding exactly the numbers it plots:
//   fig5_paths      reference, estimated and true rear-axle paths, GPS fixes, the start (x, y in m)
//   fig6_inputs     (a) wheel speed, (b) steering rate with its bounds, (c) steering angle
//   fig7_estimates  (a) heading, (b) κ, (c) μ: estimates, truth, the parameter bound of 1
//   fig8_error      time-based tracking error, estimated and true, headland turns shaded
//   table1          solver phase timings beside the paper's Table 1 (also table1.md)

#include <string>
#include <vector>

#include "render/csv_table.h"
#include "render/plot.h"
#include "render/run_data.h"

namespace ft {

/// One figure of a run: its file name without extension, a title for the PDF's metadata, the
/// drawing, and the data behind it.
struct RunFigure {
  std::string name;
  std::string title;
  plot::Figure figure;
  std::vector<CsvColumn> data;
};

/// The paper's figures and the timing table from a run, not yet written. Series whose columns
/// are absent from samples.csv (older runs) are left out; the contract's columns are required.
std::vector<RunFigure> buildRunFigures(const RunData& run);

/// Table 1 as Markdown: our phase timings (mean, p99, max) beside the paper's (average, max).
std::string table1Markdown(const RunData& run);

/// Renders every figure of the run directory into run_dir/figures/ (created if needed): each
/// figure's .png, .svg, .pdf and .csv, and table1.md. Throws CsvError or std::runtime_error naming
/// the file (and line, column or field) that could not be read or written.
void writeRunFigures(const std::string& run_dir);

}  // namespace ft
