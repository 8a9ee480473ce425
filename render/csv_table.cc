#include "render/csv_table.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engine/file_io.h"

namespace ft {

CsvTable CsvTable::read(const std::string& path) { return fromLines(readCsvFile(path)); }

CsvTable CsvTable::parse(const std::string& text, const std::string& source) {
  return fromLines(parseCsv(text, source));
}

CsvTable CsvTable::fromLines(CsvLines lines) {
  if (!lines.has_header) {
    throw CsvError(lines.source + ":1: expected a header row, found an empty file");
  }
  const std::vector<std::string>& names = lines.header.fields;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string where = lines.where(lines.header.line, c + 1);
    if (names[c].empty()) throw CsvError(where + "expected a column name, found nothing");
    for (std::size_t d = 0; d < c; ++d) {
      if (names[d] == names[c]) {
        throw CsvError(where + "column name '" + names[c] + "' repeats column " +
                       std::to_string(d + 1));
      }
    }
  }
  for (const CsvRecord& row : lines.rows) {
    if (row.fields.size() != names.size()) {
      throw CsvError(lines.where(row.line) + "expected " + std::to_string(names.size()) +
                     " fields as in the header, found " + std::to_string(row.fields.size()));
    }
  }
  CsvTable t;
  t.lines_ = std::move(lines);
  return t;
}

bool CsvTable::has(const std::string& column) const {
  for (const std::string& h : header()) {
    if (h == column) return true;
  }
  return false;
}

std::size_t CsvTable::indexOf(const std::string& column) const {
  const std::vector<std::string>& names = header();
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c] == column) return c;
  }
  throw CsvError(lines_.where(lines_.header.line) + "expected a column '" + column +
                 "' in the header, found none");
}

std::vector<double> CsvTable::numbers(const std::string& column) const {
  const std::size_t c = indexOf(column);
  std::vector<double> out(lines_.rows.size());
  for (std::size_t r = 0; r < lines_.rows.size(); ++r) {
    const CsvRecord& row = lines_.rows[r];
    if (!parseCsvNumber(row.fields[c], out[r])) {
      throw CsvError(lines_.where(row.line, c + 1) + "expected a number in column '" + column +
                     "', found '" + row.fields[c] + "'");
    }
  }
  return out;
}

std::vector<double> CsvTable::boundedNumbers(const std::string& column, double limit) const {
  const std::vector<double> out = numbers(column);
  const std::size_t c = indexOf(column);
  for (std::size_t r = 0; r < out.size(); ++r) {
    if (!(std::abs(out[r]) <= limit)) {
      char bound[32];
      std::snprintf(bound, sizeof bound, "%g", limit);
      throw CsvError(lines_.where(lines_.rows[r].line, c + 1) + "expected a finite number within " +
                     "+-" + bound + " in column '" + column + "', found '" +
                     lines_.rows[r].fields[c] + "'");
    }
  }
  return out;
}

std::vector<double> CsvTable::increasingNumbers(const std::string& column) const {
  const std::vector<double> out = numbers(column);
  const std::size_t c = indexOf(column);
  for (std::size_t r = 0; r < out.size(); ++r) {
    const CsvRecord& row = lines_.rows[r];
    if (!std::isfinite(out[r])) {
      throw CsvError(lines_.where(row.line, c + 1) + "expected a finite number in column '" +
                     column + "', found '" + row.fields[c] + "'");
    }
    if (r > 0 && !(out[r] > out[r - 1])) {
      throw CsvError(lines_.where(row.line, c + 1) + "expected '" + column +
                     "' to increase from row to row, found " + row.fields[c] + " after " +
                     lines_.rows[r - 1].fields[c] + " (line " +
                     std::to_string(lines_.rows[r - 1].line) + ")");
    }
  }
  return out;
}

std::vector<std::string> CsvTable::strings(const std::string& column) const {
  const std::size_t c = indexOf(column);
  std::vector<std::string> out;
  out.reserve(lines_.rows.size());
  for (const CsvRecord& row : lines_.rows) out.push_back(row.fields[c]);
  return out;
}

void writeCsv(const std::string& path, const std::vector<CsvColumn>& columns) {
  std::size_t rows = 0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const CsvColumn& col = columns[c];
    const std::size_t n = col.text.empty() ? col.numbers.size() : col.text.size();
    if (c == 0) rows = n;
    if (n != rows) {
      throw CsvError(path + ": column '" + col.name + "' has " + std::to_string(n) +
                     " rows, expected " + std::to_string(rows) + " as column '" + columns[0].name +
                     "'");
    }
  }
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c].name;
  out += '\n';
  char buf[64];
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) out += ',';
      const CsvColumn& col = columns[c];
      if (!col.text.empty()) {
        out += col.text[r];
      } else if (std::isnan(col.numbers[r])) {
        out += "nan";
      } else {
        std::snprintf(buf, sizeof buf, "%.10g", col.numbers[r]);
        out += buf;
      }
    }
    out += '\n';
  }
  try {
    writeFileAtomically(path, out);
  } catch (const std::runtime_error& e) {
    throw CsvError(e.what());
  }
}

}  // namespace ft
