#include "engine/csv_reader.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <system_error>

#include "engine/file_io.h"

namespace ft {
namespace {

std::string_view trimmed(std::string_view v) {
  const std::size_t first = v.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return v.substr(first, v.find_last_not_of(" \t\r") - first + 1);
}

void splitFields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trimmed(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return;
    start = comma + 1;
  }
}

/// About log10 |x| of a well-formed decimal number x (not nan or inf): the count of its integer
/// digits from the first non-zero one, or minus the zeros that follow the point, plus the
/// exponent. Only its sign matters: a number out of range is huge when it is >= 0, tiny when not.
long decimalOrder(std::string_view number) {
  const std::size_t e = number.find_first_of("eE");
  const std::string_view mantissa = number.substr(0, e);
  long exponent = 0;
  if (e != std::string_view::npos) {
    const bool negative = number[e + 1] == '-';
    const char* digits = number.data() + e + 1 + (negative || number[e + 1] == '+');
    // Exponents beyond a quarter of a long's range (far beyond any double's) are clamped to it,
    // so that neither the sign change nor adding the mantissa's digit count can overflow.
    constexpr long kHuge = std::numeric_limits<long>::max() / 4;
    if (std::from_chars(digits, number.data() + number.size(), exponent).ec != std::errc()) {
      exponent = kHuge;  // more digits than a long holds
    }
    exponent = std::clamp(exponent, -kHuge, kHuge);
    if (negative) exponent = -exponent;
  }
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t lead = mantissa.find_first_of("123456789");
  if (lead != std::string_view::npos && lead < point) {
    return static_cast<long>(point - lead) + exponent;
  }
  const std::size_t frac = mantissa.find_first_not_of('0', point + 1);
  return -static_cast<long>(frac == std::string_view::npos ? mantissa.size() : frac - point) +
         exponent;
}

}  // namespace

std::string CsvLines::where(std::size_t line, std::size_t column) const {
  return source + ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "") +
         ": ";
}

std::size_t forEachCsvLine(
    std::string_view text,
    const std::function<void(std::size_t line, const std::vector<std::string_view>& fields)>&
        record) {
  std::size_t lines = 0;
  std::vector<std::string_view> fields;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++lines;
    if (trimmed(line).empty()) continue;
    splitFields(line, fields);
    record(lines, fields);
  }
  return lines;
}

CsvLines parseCsv(const std::string& text, const std::string& source) {
  CsvLines out;
  out.source = source;
  out.lines = forEachCsvLine(text, [&](std::size_t line, const std::vector<std::string_view>& f) {
    CsvRecord record{line, std::vector<std::string>(f.begin(), f.end())};
    if (out.has_header) {
      out.rows.push_back(std::move(record));
    } else {
      out.header = std::move(record);
      out.has_header = true;
    }
  });
  return out;
}

CsvLines readCsvFile(const std::string& path) {
  std::string text;
  try {
    text = readFileText(path);
  } catch (const std::runtime_error& e) {
    throw CsvError(e.what());
  }
  return parseCsv(text, path);
}

bool parseCsvNumber(std::string_view field, double& value) {
  field = trimmed(field);
  // std::from_chars takes no '+' (printf's "%+g" writes one).
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
    if (!field.empty() && (field.front() == '+' || field.front() == '-')) return false;
  }
  if (field.empty()) return false;
  const char* first = field.data();
  const char* last = first + field.size();
  double parsed = 0.0;
  const std::from_chars_result r = std::from_chars(first, last, parsed);
  if (r.ptr != last) return false;
  if (r.ec == std::errc::result_out_of_range) {
    const double magnitude =
        decimalOrder(field) < 0 ? 0.0 : std::numeric_limits<double>::infinity();
    value = *first == '-' ? -magnitude : magnitude;
    return true;
  }
  if (r.ec != std::errc()) return false;
  value = parsed;
  return true;
}

}  // namespace ft
