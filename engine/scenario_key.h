#pragma once
// What every component needs to own scenario keys: the description of a key (KeySpec), the
// builders that declare one in a line, the error a user can fix (ScenarioError), and the read-only
// view of a resolved scenario (ScenarioReader) that a component's factory converts into its
// options. The scenario itself (YAML, --set, presets) lives in experiments/scenario.h; keeping
// only this interface down here lets the plant, estimator and controller folders declare and read
// their own keys without depending on YAML.
//
// Units are SI, except in keys whose names end in `_deg` or `_degps`, the only place degrees
// exist; ScenarioReader::getRadians() converts those once, where they enter.

#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ft {

/// Type of a scenario key's value.
enum class KeyType {
  kBool,    ///< `true` or `false`, nothing else
  kInt,     ///< a decimal integer (1.5 and 1e3 are rejected)
  kDouble,  ///< a finite decimal number
  kString,  ///< any text
  kPath,    ///< a file name: "" = none; else it must exist, and relative names are resolved
            ///< against the scenario file's folder (the working folder for --set) and stored
            ///< absolute, so a written scenario replays from anywhere
  kEnum,    ///< one of `choices`
};

/// Everything known about one scenario key.
struct KeySpec {
  std::string name;  ///< dotted name, e.g. "nmpc.horizon"; YAML nests at the dots
  KeyType type = KeyType::kString;
  std::string unit;           ///< "" for dimensionless quantities and counts
  std::string default_value;  ///< canonical text of the default (as toYaml() writes it)
  double min = 0.0;           ///< range of kInt and kDouble keys; -inf / +inf where unbounded
  double max = 0.0;
  bool min_open = false;             ///< the range excludes min
  bool max_open = false;             ///< the range excludes max
  std::vector<std::string> choices;  ///< the values of a kEnum key
  std::string doc;                   ///< one line
};

/// Shortest text that reads back as exactly `v` (std::to_chars); every double a scenario writes.
std::string formatDoubleExact(double v);

/// Builders for KeySpec, one line per key where a component declares it.
namespace keys {

/// Range of a numeric key.
struct Range {
  double min, max;
  bool min_open = false, max_open = false;
};

/// [a, b]
inline Range closed(double a, double b) { return {a, b}; }
/// (a, b]
inline Range aboveUpTo(double a, double b) { return {a, b, true, false}; }
/// [a, +inf)
inline Range atLeast(double a) { return {a, std::numeric_limits<double>::infinity()}; }

KeySpec real(std::string name, std::string unit, double default_value, Range r, std::string doc);
KeySpec integer(std::string name, long long default_value, Range r, std::string doc);
KeySpec flag(std::string name, bool default_value, std::string doc);
KeySpec path(std::string name, std::string doc);
KeySpec choice(std::string name, std::vector<std::string> choices, std::string default_value,
               std::string doc);

/// Appends `more` to `to` (a component's key list built in parts).
inline void append(std::vector<KeySpec>& to, std::vector<KeySpec> more) {
  to.insert(to.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
}

/// The three fault windows every noisy sensor has (vehicle/sensor_fault.h), as seven keys
/// PREFIX.stuck_start_s, .stuck_duration_s, .stale_start_s, .stale_duration_s,
/// .nonfinite_start_s, .nonfinite_duration_s and .nonfinite_inf. `noun` names the sensor in the
/// docs ("the gyro"), `freezes` says what sticks ("the gyro's readings freeze") and `held` what a
/// stale sensor keeps ("its last readings held").
std::vector<KeySpec> sensorFaultWindows(const std::string& prefix, const std::string& noun,
                                        const std::string& freezes, const std::string& held);

}  // namespace keys

/// A configuration error a user can fix. what() is "WHERE: MESSAGE", where WHERE is
/// "FILE:LINE:COLUMN" (1-based) for YAML, "--set" for overrides, "preset 'NAME'", or "scenario"
/// for a rule between keys found when a component is built.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& where, const std::string& key, const std::string& message);
  /// Where the bad input came from ("" when nowhere in particular).
  const std::string& where() const { return where_; }
  /// The key at fault ("" when the error is not about one key, e.g. malformed YAML).
  const std::string& key() const { return key_; }

 private:
  std::string where_;
  std::string key_;
};

/// Read-only view of a resolved scenario: a value for every registered key. Getting an unknown
/// key, or one of another type, is a programming error (std::logic_error).
class ScenarioReader {
 public:
  virtual ~ScenarioReader() = default;
  virtual bool getBool(const std::string& key) const = 0;
  virtual long long getInt(const std::string& key) const = 0;
  virtual double getDouble(const std::string& key) const = 0;
  /// The value of a kString, kPath or kEnum key.
  virtual std::string getString(const std::string& key) const = 0;
  /// The canonical text of any key's value, as a scenario file writes it (strings unquoted).
  virtual std::string text(const std::string& key) const = 0;
  /// The value of a `_deg` key in rad, or of a `_degps` key in rad/s.
  double getRadians(const std::string& key) const;
};

}  // namespace ft
