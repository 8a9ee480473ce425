#include "engine/measurement_log.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>

#include "engine/csv_reader.h"
#include "engine/file_io.h"
#include "engine/scenario_key.h"

namespace ft {
namespace {

using Need = LogColumn::Need;

// Positions of the known columns in the table, so reading and writing name them once.
enum Col : std::size_t {
  kT,
  kGpsX,
  kGpsY,
  kGpsValid,
  kDelta,
  kU1,
  kU2,
  kCmdU1,
  kCmdU2,
  kCmdBrake,
  kColumnCount
};

std::string fieldList(const std::vector<LogColumn>& columns, Need need) {
  std::string s;
  for (const LogColumn& c : columns) {
    if (c.need == need) s += (s.empty() ? "" : ", ") + std::string(c.name);
  }
  return s;
}

}  // namespace

// clang-format off
const std::vector<LogColumn>& measurementLogColumns() {
  static const std::vector<LogColumn> columns = {
    {"t_s", "s", "time stamp of the sample; strictly increasing", Need::kRequired},
    {"gps_x_m", "m", "GPS antenna fix, east; may be empty or nan where gps_valid is 0", Need::kRequired},
    {"gps_y_m", "m", "GPS antenna fix, north; may be empty or nan where gps_valid is 0", Need::kRequired},
    {"gps_valid", "", "1 for a fix to use (e.g. RTK fixed), 0 for none or one to ignore (dropout, RTK float, single)", Need::kRequired},
    {"delta_rad", "rad", "steering-angle reading, bicycle-equivalent", Need::kRequired},
    {"u1_mps", "m/s", "wheel-speed reading over the interval that ends at t_s", Need::kRequired},
    {"u2_radps", "rad/s", "steering-rate reading over the interval that ends at t_s", Need::kRequired},
    {"cmd_u1_mps", "m/s", "wheel-speed command issued after the sample (the MHE's input guess for the next interval); absent: u1_mps", Need::kOptional},
    {"cmd_u2_radps", "rad/s", "steering-rate command issued after the sample; absent: u2_radps", Need::kOptional},
    {"cmd_brake", "", "1 if the command was a brake to a stop (the MHE's guess is then zero input); absent: 0", Need::kOptional},
  };
  return columns;
}
// clang-format on

MeasurementLog parseMeasurementLog(const std::string& text, const std::string& source) {
  const std::vector<LogColumn>& known = measurementLogColumns();
  static_assert(kColumnCount == 10, "the Col enum follows measurementLogColumns()");
  const CsvLines csv = parseCsv(text, source);
  if (!csv.has_header) {
    throw MeasurementLogError(source + ": empty measurement log: expected a header row naming " +
                              fieldList(known, Need::kRequired));
  }
  const std::size_t tail_start = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (text.find_first_not_of(" \t\r", tail_start) != std::string::npos) {
    throw MeasurementLogError(csv.where(csv.lines) +
                              "truncated last line: it has no line end (the file was cut off "
                              "while being written?)");
  }

  // Header: each known column's field index; names unknown to the format are read past.
  MeasurementLog log;
  log.source = source;
  std::vector<std::size_t> at(known.size(), SIZE_MAX);
  std::map<std::string, std::size_t> seen;
  for (std::size_t f = 0; f < csv.header.fields.size(); ++f) {
    const std::string& name = csv.header.fields[f];
    if (name.empty()) {
      throw MeasurementLogError(csv.where(csv.header.line, f + 1) +
                                "empty column name in the header");
    }
    if (const auto [it, fresh] = seen.emplace(name, f); !fresh) {
      throw MeasurementLogError(csv.where(csv.header.line, f + 1) + "column '" + name +
                                "' named twice (also column " + std::to_string(it->second + 1) +
                                ")");
    }
    std::size_t c = 0;
    while (c < known.size() && name != known[c].name) ++c;
    if (c < known.size()) {
      at[c] = f;
    } else {
      log.ignored_columns.push_back(name);
    }
  }
  for (std::size_t c = 0; c < known.size(); ++c) {
    if (known[c].need == Need::kRequired && at[c] == SIZE_MAX) {
      throw MeasurementLogError(csv.where(csv.header.line) + "missing column '" + known[c].name +
                                "' [" + known[c].unit + "]; a measurement log needs " +
                                fieldList(known, Need::kRequired));
    }
  }
  if ((at[kCmdU1] == SIZE_MAX) != (at[kCmdU2] == SIZE_MAX)) {
    const std::size_t missing = at[kCmdU1] == SIZE_MAX ? kCmdU1 : kCmdU2;
    throw MeasurementLogError(csv.where(csv.header.line) + "missing column '" +
                              known[missing].name +
                              "': the command is logged as both cmd_u1_mps and cmd_u2_radps or "
                              "not at all");
  }
  log.has_command = at[kCmdU1] != SIZE_MAX;

  log.samples.reserve(csv.rows.size());
  for (const CsvRecord& row : csv.rows) {
    if (row.fields.size() != csv.header.fields.size()) {
      throw MeasurementLogError(
          csv.where(row.line) + "expected " + std::to_string(csv.header.fields.size()) +
          " fields as the header has, found " + std::to_string(row.fields.size()));
    }
    // The value of known column c; `absent` where the column is not in the log.
    auto number = [&](std::size_t c, double absent, bool finite_only = true) {
      if (at[c] == SIZE_MAX) return absent;
      const std::string& field = row.fields[at[c]];
      double v = 0.0;
      if (!parseCsvNumber(field, v) || (finite_only && !std::isfinite(v))) {
        throw MeasurementLogError(csv.where(row.line, at[c] + 1) + "column '" + known[c].name +
                                  "': expected a finite number [" + known[c].unit + "], found '" +
                                  field + "'");
      }
      return v;
    };
    auto flag = [&](std::size_t c) {
      if (at[c] == SIZE_MAX) return false;
      const std::string& field = row.fields[at[c]];
      if (field != "0" && field != "1") {
        throw MeasurementLogError(csv.where(row.line, at[c] + 1) + "column '" + known[c].name +
                                  "': expected 0 or 1, found '" + field + "'");
      }
      return field == "1";
    };
    LogSample s;
    s.line = row.line;
    s.y.t_s = number(kT, 0.0);
    s.y.gps_valid = flag(kGpsValid);
    if (s.y.gps_valid) {
      s.y.gps_W_m = Eigen::Vector2d(number(kGpsX, 0.0), number(kGpsY, 0.0));
    } else {
      // An invalid fix is never weighed (its rows leave the MHE's cost and the EKF's update), but
      // a non-finite value would still poison the arithmetic: an empty or nan one reads as 0.
      for (const std::size_t c : {kGpsX, kGpsY}) {
        const std::string& field = row.fields[at[c]];
        const double v = field.empty() ? 0.0 : number(c, 0.0, false);
        if (std::isinf(v)) number(c, 0.0);  // throws: inf is no placeholder
        s.y.gps_W_m(c == kGpsX ? 0 : 1) = std::isnan(v) ? 0.0 : v;
      }
    }
    s.y.delta_rad = number(kDelta, 0.0);
    s.y.u1_mps = number(kU1, 0.0);
    s.y.u2_radps = number(kU2, 0.0);
    s.command.u1_mps = number(kCmdU1, s.y.u1_mps);
    s.command.u2_radps = number(kCmdU2, s.y.u2_radps);
    s.command.brake = flag(kCmdBrake);
    if (!log.samples.empty()) {
      const LogSample& last = log.samples.back();
      if (s.y.t_s == last.y.t_s) {
        throw MeasurementLogError(csv.where(row.line, at[kT] + 1) + "duplicate time stamp t_s " +
                                  formatDoubleExact(s.y.t_s) + " (also on line " +
                                  std::to_string(last.line) + ")");
      }
      if (s.y.t_s < last.y.t_s) {
        throw MeasurementLogError(csv.where(row.line, at[kT] + 1) + "time goes backwards: t_s " +
                                  formatDoubleExact(s.y.t_s) + " after " +
                                  formatDoubleExact(last.y.t_s) + " on line " +
                                  std::to_string(last.line) + " (rows must be in increasing time)");
      }
    }
    log.samples.push_back(s);
  }
  return log;
}

MeasurementLog readMeasurementLog(const std::string& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw MeasurementLogError(path + ": cannot open the file: " + ec.message());
  if (size > max_bytes) {
    throw MeasurementLogError(path + ": " + std::to_string(size) +
                              " bytes, more than a measurement log may have (" +
                              std::to_string(max_bytes) + " bytes); split the log");
  }
  std::string text;
  try {
    text = readFileText(path);
  } catch (const std::runtime_error& e) {
    throw MeasurementLogError(e.what());
  }
  return parseMeasurementLog(text, path);
}

std::string measurementLogHeader() {
  std::string s;
  for (const LogColumn& c : measurementLogColumns())
    s += (s.empty() ? "" : ",") + std::string(c.name);
  return s + "\n";
}

std::string measurementLogRow(const Measurement& y, const Command& command) {
  const double values[kColumnCount] = {
      y.t_s,    y.gps_W_m.x(), y.gps_W_m.y(),  y.gps_valid ? 1.0 : 0.0, y.delta_rad,
      y.u1_mps, y.u2_radps,    command.u1_mps, command.u2_radps,        command.brake ? 1.0 : 0.0};
  std::string s;
  for (std::size_t c = 0; c < kColumnCount; ++c) {
    if (c) s += ',';
    s += c == kGpsValid || c == kCmdBrake ? (values[c] != 0.0 ? "1" : "0")
                                          : formatDoubleExact(values[c]);
  }
  return s + "\n";
}

}  // namespace ft
