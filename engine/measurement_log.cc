#include "engine/measurement_log.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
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
  kImuValid,
  kGyroX,
  kGyroY,
  kGyroZ,
  kAccelX,
  kAccelY,
  kAccelZ,
  kColumnCount
};

// The IMU's columns: a log has all of them or none.
constexpr std::size_t kImuColumns[] = {kImuValid, kGyroX,  kGyroY, kGyroZ,
                                       kAccelX,   kAccelY, kAccelZ};

std::string fieldList(const std::vector<LogColumn>& columns, Need need) {
  std::string s;
  for (const LogColumn& c : columns) {
    if (c.need == need) s += (s.empty() ? "" : ", ") + std::string(c.name);
  }
  return s;
}

std::string imuColumnList(const std::vector<LogColumn>& columns) {
  std::string s;
  for (const std::size_t c : kImuColumns)
    s += (s.empty() ? "" : ", ") + std::string(columns[c].name);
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
    {"imu_valid", "", "1 for an IMU sample to use, 0 for none (its six values may then be empty or nan); absent: 0, no IMU", Need::kOptional},
    {"gyro_x_radps", "rad/s", "IMU angular rate about the vehicle's forward axis, mean over the interval that ends at t_s; absent: 0", Need::kOptional},
    {"gyro_y_radps", "rad/s", "the same about the left axis; absent: 0", Need::kOptional},
    {"gyro_z_radps", "rad/s", "the same about the up axis; absent: 0", Need::kOptional},
    {"accel_x_mps2", "m/s^2", "IMU specific force (acceleration less gravity) along the vehicle's forward axis, mean over the interval; absent: 0", Need::kOptional},
    {"accel_y_mps2", "m/s^2", "the same along the left axis; absent: 0", Need::kOptional},
    {"accel_z_mps2", "m/s^2", "the same along the up axis (+g at rest on level ground); absent: 0", Need::kOptional},
  };
  return columns;
}
// clang-format on

MeasurementLog parseMeasurementLog(const std::string& text, const std::string& source) {
  const std::vector<LogColumn>& known = measurementLogColumns();
  static_assert(kColumnCount == 17, "the Col enum follows measurementLogColumns()");
  auto where = [&](std::size_t line, std::size_t column = 0) {
    return source + ":" + std::to_string(line) + (column > 0 ? ":" + std::to_string(column) : "") +
           ": ";
  };
  const std::size_t tail_start = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  if (text.find_first_not_of(" \t\r", tail_start) != std::string::npos) {
    const auto last_line = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
    throw MeasurementLogError(where(last_line) +
                              "truncated last line: it has no line end (the file was cut off "
                              "while being written?)");
  }

  MeasurementLog log;
  log.source = source;
  std::vector<std::size_t> at(known.size(), SIZE_MAX);  // each known column's field index
  std::size_t header_fields = 0;

  // Header: names unknown to the format are read past.
  auto readHeader = [&](std::size_t line, const std::vector<std::string_view>& fields) {
    header_fields = fields.size();
    std::map<std::string_view, std::size_t> seen;
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const std::string name(fields[f]);
      if (name.empty()) throw MeasurementLogError(where(line, f + 1) + "empty column name");
      if (const auto [it, fresh] = seen.emplace(fields[f], f); !fresh) {
        throw MeasurementLogError(where(line, f + 1) + "column '" + name +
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
        throw MeasurementLogError(where(line) + "missing column '" + known[c].name + "' [" +
                                  known[c].unit + "]; a measurement log needs " +
                                  fieldList(known, Need::kRequired));
      }
    }
    if ((at[kCmdU1] == SIZE_MAX) != (at[kCmdU2] == SIZE_MAX)) {
      const std::size_t missing = at[kCmdU1] == SIZE_MAX ? kCmdU1 : kCmdU2;
      throw MeasurementLogError(where(line) + "missing column '" + known[missing].name +
                                "': the command is logged as both cmd_u1_mps and cmd_u2_radps "
                                "or not at all");
    }
    log.has_command = at[kCmdU1] != SIZE_MAX;
    std::size_t imu_present = 0;
    for (const std::size_t c : kImuColumns) imu_present += at[c] != SIZE_MAX ? 1 : 0;
    if (imu_present != 0 && imu_present != std::size(kImuColumns)) {
      const std::size_t* missing = std::find_if(std::begin(kImuColumns), std::end(kImuColumns),
                                                [&](std::size_t c) { return at[c] == SIZE_MAX; });
      throw MeasurementLogError(where(line) + "missing column '" + known[*missing].name +
                                "': the IMU is logged as all of " + imuColumnList(known) +
                                " or not at all");
    }
    log.has_imu = imu_present != 0;
  };

  auto readRow = [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (fields.size() != header_fields) {
      throw MeasurementLogError(where(line) + "expected " + std::to_string(header_fields) +
                                " fields as the header has, found " +
                                std::to_string(fields.size()));
    }
    auto refuse = [&](std::size_t c, const char* expected) {
      throw MeasurementLogError(where(line, at[c] + 1) + "column '" + known[c].name +
                                "': expected " + expected + ", found '" +
                                std::string(fields[at[c]]) + "'");
    };
    // The value of known column c; `absent` where the column is not in the log.
    auto number = [&](std::size_t c, double absent) {
      if (at[c] == SIZE_MAX) return absent;
      double v = 0.0;
      if (!parseCsvNumber(fields[at[c]], v) || !std::isfinite(v)) {
        refuse(c, (std::string("a finite number [") + known[c].unit + "]").c_str());
      }
      return v;
    };
    auto flag = [&](std::size_t c) {
      if (at[c] == SIZE_MAX) return false;
      if (fields[at[c]] != "0" && fields[at[c]] != "1") refuse(c, "0 or 1");
      return fields[at[c]] == "1";
    };
    LogSample s;
    s.line = line;
    s.y.t_s = number(kT, 0.0);
    s.y.gps_valid = flag(kGpsValid);
    // A value of an invalid reading (the fix of gps_valid 0, the IMU's of imu_valid 0) is never
    // weighed, but a non-finite one would still poison the arithmetic: empty or nan reads as 0.
    auto unlessInvalid = [&](std::size_t c, bool valid) {
      if (at[c] == SIZE_MAX) return 0.0;
      double v = 0.0;
      const bool placeholder =
          !valid && (fields[at[c]].empty() || (parseCsvNumber(fields[at[c]], v) && std::isnan(v)));
      return placeholder ? 0.0 : number(c, 0.0);
    };
    // One field after the other, so a row's first bad field is the one named.
    for (int i = 0; i < 2; ++i) s.y.gps_W_m(i) = unlessInvalid(kGpsX + i, s.y.gps_valid);
    s.y.delta_rad = number(kDelta, 0.0);
    s.y.u1_mps = number(kU1, 0.0);
    s.y.u2_radps = number(kU2, 0.0);
    s.command.u1_mps = number(kCmdU1, s.y.u1_mps);
    s.command.u2_radps = number(kCmdU2, s.y.u2_radps);
    s.command.brake = flag(kCmdBrake);
    s.y.imu_valid = flag(kImuValid);
    for (int i = 0; i < 3; ++i) s.y.gyro_B_radps(i) = unlessInvalid(kGyroX + i, s.y.imu_valid);
    for (int i = 0; i < 3; ++i) s.y.accel_B_mps2(i) = unlessInvalid(kAccelX + i, s.y.imu_valid);
    if (!log.samples.empty()) {
      const LogSample& last = log.samples.back();
      if (s.y.t_s == last.y.t_s) {
        throw MeasurementLogError(where(line, at[kT] + 1) + "duplicate time stamp t_s " +
                                  formatDoubleExact(s.y.t_s) + " (also on line " +
                                  std::to_string(last.line) + ")");
      }
      if (s.y.t_s < last.y.t_s) {
        throw MeasurementLogError(where(line, at[kT] + 1) + "time goes backwards: t_s " +
                                  formatDoubleExact(s.y.t_s) + " after " +
                                  formatDoubleExact(last.y.t_s) + " on line " +
                                  std::to_string(last.line) + " (rows must be in increasing time)");
      }
    }
    log.samples.push_back(s);
  };

  log.samples.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
  bool have_header = false;
  forEachCsvLine(text, [&](std::size_t line, const std::vector<std::string_view>& fields) {
    if (have_header) {
      readRow(line, fields);
    } else {
      readHeader(line, fields);
      have_header = true;
    }
  });
  if (!have_header) {
    throw MeasurementLogError(source + ": empty measurement log: expected a header row naming " +
                              fieldList(known, Need::kRequired));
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

std::string measurementLogHeader(bool with_imu) {
  const std::vector<LogColumn>& columns = measurementLogColumns();
  const std::size_t n = with_imu ? kColumnCount : kImuValid;
  std::string s;
  for (std::size_t c = 0; c < n; ++c) s += (s.empty() ? "" : ",") + std::string(columns[c].name);
  return s + "\n";
}

std::string measurementLogRow(const Measurement& y, const Command& command, bool with_imu) {
  const double values[kColumnCount] = {y.t_s,
                                       y.gps_W_m.x(),
                                       y.gps_W_m.y(),
                                       y.gps_valid ? 1.0 : 0.0,
                                       y.delta_rad,
                                       y.u1_mps,
                                       y.u2_radps,
                                       command.u1_mps,
                                       command.u2_radps,
                                       command.brake ? 1.0 : 0.0,
                                       y.imu_valid ? 1.0 : 0.0,
                                       y.gyro_B_radps.x(),
                                       y.gyro_B_radps.y(),
                                       y.gyro_B_radps.z(),
                                       y.accel_B_mps2.x(),
                                       y.accel_B_mps2.y(),
                                       y.accel_B_mps2.z()};
  const std::size_t n = with_imu ? kColumnCount : kImuValid;
  std::string s;
  for (std::size_t c = 0; c < n; ++c) {
    if (c) s += ',';
    s += c == kGpsValid || c == kCmdBrake || c == kImuValid ? (values[c] != 0.0 ? "1" : "0")
                                                            : formatDoubleExact(values[c]);
  }
  return s + "\n";
}

}  // namespace ft
