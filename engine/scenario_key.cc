#include "engine/scenario_key.h"

#include <charconv>
#include <cstdint>
#include <system_error>

#include "engine/component_registry.h"

namespace ft {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

KeySpec make(std::string name, KeyType type, std::string unit, std::string default_value,
             keys::Range r, std::string doc) {
  return {
      std::move(name), type, std::move(unit), std::move(default_value), r.min, r.max, r.min_open,
      r.max_open,      {},   std::move(doc)};
}

}  // namespace

std::string formatDoubleExact(double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) throw std::logic_error("formatDoubleExact: buffer too small");
  return std::string(buffer, end);
}

namespace keys {

KeySpec real(std::string name, std::string unit, double default_value, Range r, std::string doc) {
  return make(std::move(name), KeyType::kDouble, std::move(unit), formatDoubleExact(default_value),
              r, std::move(doc));
}

KeySpec integer(std::string name, long long default_value, Range r, std::string doc) {
  return make(std::move(name), KeyType::kInt, "", std::to_string(default_value), r, std::move(doc));
}

KeySpec flag(std::string name, bool default_value, std::string doc) {
  return make(std::move(name), KeyType::kBool, "", default_value ? "true" : "false", {0, 0},
              std::move(doc));
}

KeySpec path(std::string name, std::string doc) {
  return make(std::move(name), KeyType::kPath, "", "", {0, 0}, std::move(doc));
}

KeySpec choice(std::string name, std::vector<std::string> choices, std::string default_value,
               std::string doc) {
  KeySpec k =
      make(std::move(name), KeyType::kEnum, "", std::move(default_value), {0, 0}, std::move(doc));
  k.choices = std::move(choices);
  return k;
}

std::vector<KeySpec> sensorFaultWindows(const std::string& prefix, const std::string& noun,
                                        const std::string& freezes, const std::string& held) {
  const std::string never = " from here; negative = never";
  return {
      real(prefix + ".stuck_start_s", "s", -1.0, closed(-1, 3600), "fault: " + freezes + never),
      real(prefix + ".stuck_duration_s", "s", 0.0, closed(0, 3600),
           "fault: how long " + noun + " stays stuck"),
      real(prefix + ".stale_start_s", "s", -1.0, closed(-1, 3600),
           "fault: " + noun + " stops updating (" + held + ")" + never),
      real(prefix + ".stale_duration_s", "s", 0.0, closed(0, 3600),
           "fault: how long " + noun + " stays stale"),
      real(prefix + ".nonfinite_start_s", "s", -1.0, closed(-1, 3600),
           "fault: " + noun + " reads NaN (or +inf)" + never),
      real(prefix + ".nonfinite_duration_s", "s", 0.0, closed(0, 3600),
           "fault: how long " + noun + " reads non-finite"),
      flag(prefix + ".nonfinite_inf", false,
           "fault: " + noun + "'s non-finite reading is +inf rather than NaN"),
  };
}

}  // namespace keys

ScenarioError::ScenarioError(const std::string& where, const std::string& key,
                             const std::string& message)
    : std::runtime_error(where.empty() ? message : where + ": " + message),
      where_(where),
      key_(key) {}

double ScenarioReader::getRadians(const std::string& key) const {
  if (!endsWith(key, "_deg") && !endsWith(key, "_degps")) {
    throw std::logic_error("ScenarioReader::getRadians: key '" + key + "' is not in degrees");
  }
  return getDouble(key) * kPi / 180.0;
}

std::uint64_t& componentGeneration() {
  static std::uint64_t generation = 0;
  return generation;
}

}  // namespace ft
