#pragma once
// The one reader of this project's CSV files (recorded runs' samples.csv and timing.csv, reference
// paths): lines split at commas, no quoting. A trailing '\r' is dropped (Windows line ends) and
// lines holding only white space are skipped; each field is trimmed of spaces and tabs. The first
// line left is the header. Errors point at "FILE:LINE:COLUMN" (1-based); what a field must hold,
// and what a row must look like, is for the caller to check and say.

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ft {

/// A malformed or missing CSV file; what() reads "FILE:LINE:COLUMN: what was expected, found".
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One non-blank line of a CSV file, split at its commas.
struct CsvRecord {
  std::size_t line = 0;  ///< 1-based line number in the file
  std::vector<std::string> fields;
};

/// A CSV file's non-blank lines: the header, then the rows.
struct CsvLines {
  std::string source;       ///< the file's name, as errors give it
  std::size_t lines = 0;    ///< lines in the file, blank ones included
  bool has_header = false;  ///< false for a file of blank lines only
  CsvRecord header;
  std::vector<CsvRecord> rows;

  /// "SOURCE:LINE: " or, for a column > 0 (1-based), "SOURCE:LINE:COLUMN: ".
  std::string where(std::size_t line, std::size_t column = 0) const;
};

/// Splits CSV text; `source` names it in errors. Never throws for the text's content.
CsvLines parseCsv(const std::string& text, const std::string& source);

/// The same split, one line at a time, for a text too large to hold split: calls
/// `record(line, fields)` for each non-blank line, `line` 1-based, `fields` views into `text`
/// valid during the call. Returns the number of lines, blank ones included.
std::size_t forEachCsvLine(
    std::string_view text,
    const std::function<void(std::size_t line, const std::vector<std::string_view>& fields)>&
        record);

/// Reads (engine/file_io.h readFileText) and splits a file. Throws CsvError "PATH: cannot open the
/// file: REASON" or "PATH: cannot read the file: REASON".
CsvLines readCsvFile(const std::string& path);

/// Parses a field as a number, locale-free: decimal or exponent notation with an optional sign,
/// and "nan", "-nan" (what printf writes for a NaN), "inf", "-inf". A magnitude beyond the range
/// of double reads as infinity, one below it as zero. False for anything else, an empty field
/// included.
bool parseCsvNumber(std::string_view field, double& value);

}  // namespace ft
