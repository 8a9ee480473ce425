#pragma once
// Figures of a batch directory: the distribution of the headline errors per alternative
// as box plots, the CDF of the true time-based error over every scored sample, and the error
// against soil wetness when the batch varied the soil. Read from batch.csv and
// batch_error_samples.csv, written into DIR/figures/ as PNG, SVG and PDF with their CSV.

#include <string>

namespace ft {

/// Renders the batch figures of `batch_dir`. Throws CsvError or std::runtime_error naming the
/// file that could not be read or written.
void writeBatchFigures(const std::string& batch_dir);

}  // namespace ft
