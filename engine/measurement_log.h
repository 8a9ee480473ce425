#pragma once
// The measurement log (docs/outputs.md, "measurements.csv"): what an estimator sees, sample by
// sample, as CSV — the format `fieldtrack run --log-measurements` writes and `fieldtrack replay`
// reads, and the one to export a real tractor's logger into. It has no dependency beyond the
// engine, so other front ends (a Python module) can read and write it too.
//
// Format: a header row naming the columns, then one row per sample, every row ending in a line
// end (a last line without one is taken as truncated). Columns are found by name, in any order;
// measurementLogColumns() lists the known ones with their units. A required column that is
// missing is an error; a column the table does not know is read past and reported
// (MeasurementLog::ignored_columns), so a logger may add columns and a later fieldtrack may learn
// them without breaking older logs. The IMU's seven columns (imu_valid, gyro_*_radps,
// accel_*_mps2, in the vehicle frame B as Measurement holds them) are optional, all or none:
// without them a sample's imu_valid is false and its vectors zero, as on the kinematic plant.
// Numbers are decimal text; nan and inf are refused, except in the values of an invalid reading
// (the fix of gps_valid 0, the IMU's of imu_valid 0), which may be empty or nan. Time stamps
// strictly increase. Frames: world x east, y north (the scenario's frame).
//
// The per-sensor time stamps of Measurement (gps_stamp_s, ...) are not in the format: no
// estimator reads them (only the loop supervisor's stale-sensor check, which a replay does not
// run), and a stale sensor's held reading, which the estimator does see, is in the row. A log's
// samples therefore carry NaN stamps, as a plant without stamps gives.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/types.h"

namespace ft {

/// A malformed, missing or oversized log; what() reads "FILE:LINE:COLUMN: what was expected,
/// found" (LINE and COLUMN 1-based, left out where they do not apply).
class MeasurementLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One column of the log format: name (its unit in the suffix), unit, meaning, and whether a log
/// must have it.
struct LogColumn {
  enum class Need {
    kRequired,
    kOptional,  ///< absent: the default the meaning states
  };
  const char* name;
  const char* unit;  ///< "" for flags
  const char* meaning;
  Need need;
};

/// The columns of the log format, in the order the writer writes them.
const std::vector<LogColumn>& measurementLogColumns();

/// Largest log the reader accepts [bytes]; the size is checked before the file is read.
inline constexpr std::uintmax_t kMaxMeasurementLogBytes = std::uintmax_t{1} << 30;  // 1 GiB

/// One row of a log: the sample the estimator is handed and the command issued after it.
struct LogSample {
  Measurement y;  ///< y.t_s is the row's time stamp
  Command command;
  std::size_t line = 0;  ///< 1-based line in the file
};

struct MeasurementLog {
  std::string source;  ///< the file's name, as errors give it
  std::vector<LogSample> samples;
  /// Whether the log holds the issued command (cmd_u1_mps, cmd_u2_radps); without it a sample's
  /// command reads as its measured input (u1_mps, u2_radps), brake 0.
  bool has_command = false;
  /// Whether the log holds the IMU's columns; without them every sample's imu_valid is false.
  bool has_imu = false;
  std::vector<std::string> ignored_columns;  ///< header names the format does not know
};

/// Parses log text; `source` names it in errors.
/// @throws MeasurementLogError for an empty text, a missing header, a missing required column, a
///         column named twice, a row with another field count than the header, a field that is
///         not a number (nan and inf included, except as above), some of the IMU's columns
///         without the others, a flag other than 0 or 1, a
///         time stamp not above the previous row's (duplicate or backwards, naming both lines),
///         and a last line without a line end.
MeasurementLog parseMeasurementLog(const std::string& text, const std::string& source);

/// Reads a log file; refuses one larger than max_bytes before reading it.
MeasurementLog readMeasurementLog(const std::string& path,
                                  std::uintmax_t max_bytes = kMaxMeasurementLogBytes);

/// The header row of the format, with its line end; the IMU's columns only with_imu.
std::string measurementLogHeader(bool with_imu);

/// One row, with its line end: every number written as the shortest text that reads back to the
/// same double (formatDoubleExact), so a replay sees the very bits the loop's estimator saw; the
/// IMU's columns only with_imu (as the header has them).
std::string measurementLogRow(const Measurement& y, const Command& command, bool with_imu);

}  // namespace ft
