#pragma once
// A recorded run's CSV files (samples.csv, timing.csv: docs/design.md, section 10) read back for
// figures. One header row, then one row per sample, comma separated, no quoting, split by the
// project's one CSV reader (engine/csv_reader.h, which also says how numbers are read). Malformed
// input is an error that names the file, the line and the column (1-based).

#include <cstddef>
#include <string>
#include <vector>

#include "engine/csv_reader.h"

namespace ft {

/// A CSV table held as text, converted column by column on request.
class CsvTable {
 public:
  /// Reads a file. Throws CsvError if it cannot be read, has no header, has an empty or repeated
  /// column name, or a row whose field count differs from the header's.
  static CsvTable read(const std::string& path);
  /// Parses text; `source` names it in errors.
  static CsvTable parse(const std::string& text, const std::string& source);

  const std::vector<std::string>& header() const { return lines_.header.fields; }
  std::size_t rows() const { return lines_.rows.size(); }
  /// The file's name, as errors give it.
  const std::string& source() const { return lines_.source; }
  bool has(const std::string& column) const;

  /// The column as numbers. Throws CsvError for a missing column or a field that is not a number.
  std::vector<double> numbers(const std::string& column) const;
  /// The column as numbers, each finite and within [-limit, limit]. Throws CsvError as numbers()
  /// and, naming the line and column, for a NaN, an infinity or a magnitude beyond `limit`.
  std::vector<double> boundedNumbers(const std::string& column, double limit) const;
  /// The column as finite numbers that increase strictly from row to row (a time column). Throws
  /// CsvError as numbers() and, naming the line and column, for a value that is not finite or
  /// does not exceed the one before it.
  std::vector<double> increasingNumbers(const std::string& column) const;
  /// The column as text. Throws CsvError for a missing column.
  std::vector<std::string> strings(const std::string& column) const;

 private:
  /// The table of split lines, its header and row lengths checked.
  static CsvTable fromLines(CsvLines lines);
  std::size_t indexOf(const std::string& column) const;

  CsvLines lines_;  ///< the header and the rows, each with its line number
};

/// One column of a CSV file to write: numbers, or text when `text` is not empty.
struct CsvColumn {
  std::string name;
  std::vector<double> numbers;
  std::vector<std::string> text;
};

/// Writes the columns with a header row; numbers as %.10g, NaN as "nan"; atomically
/// (engine/file_io.h). Throws CsvError when the columns differ in length or the file cannot be
/// written (naming the file and the reason).
void writeCsv(const std::string& path, const std::vector<CsvColumn>& columns);

}  // namespace ft
