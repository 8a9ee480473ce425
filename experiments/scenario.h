#pragma once
// Scenario configuration (docs/design.md, section 10): the registry of every scenario key, YAML
// files, `--set key=value` overrides, presets, and the fully resolved scenario written back as YAML
// that replays the run bit for bit.
//
// The registry (scenario_keys.cc) is the one place where a key's name, type, unit, default, range
// and documentation live; everything else (parsing, range checks, `fieldtrack keys`, the YAML and
// JSON writers) reads it. Units are SI, except in keys whose names end in `_deg` or `_degps`, the
// only place degrees exist; getRadians() converts those once, where they enter.
//
// Precedence, lowest first: the registry defaults (= the `paper` preset), a preset, a scenario
// file (its own `preset: NAME`, then its `stack: NAME`, applied before its keys), then each
// `--set` in order. Setting `stack` anywhere applies that stack's layer of overrides at that
// point (scenarioStacks()), like a preset: what was set before it is overridden, what comes after
// it overrides the layer.

#include <nlohmann/json.hpp>

#include <cstdint>

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "engine/scenario_key.h"

namespace ft {

/// The registry: the loop's keys and those of every registered component, grouped in sections (a
/// section's keys follow one another, in the order the section first appears); toYaml(), toJson()
/// and keysTable() follow this order. Built on first use and again after a plug-in registers
/// components; checked for consistency each time (unique names, valid defaults, degrees only in
/// _deg/_degps keys): a broken table throws std::logic_error.
const std::vector<KeySpec>& scenarioKeys();

/// The key table as the registrations declare it, unchecked (scenario_keys.cc).
std::vector<KeySpec> buildScenarioKeys();

/// For `fieldtrack components`: every registered component by kind, with its origin, description
/// and the keys it owns.
std::string componentsTable();

/// The registry entry called `name`, or nullptr.
const KeySpec* findScenarioKey(std::string_view name);

/// A named set of overrides applied on top of whatever is set already.
struct Preset {
  std::string name;
  std::string doc;
  std::vector<std::pair<std::string, std::string>> overrides;  ///< key, value text
};

/// The presets: paper (the defaults), dry, mud, hard.
const std::vector<Preset>& scenarioPresets();

/// The stacks, values of the key `stack`: the layer of overrides each applies when `stack` is
/// set (docs/design.md, section 10). `paper` puts every key another stack sets back to its
/// registry default; no stack sets a key a preset sets, so a preset and a stack compose.
const std::vector<Preset>& scenarioStacks();

/// A value for every key of the registry. A mutating call that throws leaves the scenario as it
/// was. Getting an unknown key or with the wrong type is a programming error: std::logic_error,
/// and so is using a scenario made before a plug-in added keys.
class Scenario final : public ScenarioReader {
 public:
  /// Every key at its default: the built-in `paper` scenario.
  static Scenario defaults();
  /// defaults() with the preset `name` applied; an unknown name is a ScenarioError listing the
  /// valid ones.
  static Scenario fromPreset(const std::string& name);

  /// Applies the preset `name` on top of the current values.
  void applyPreset(const std::string& name);
  /// Merges a scenario file: nested maps become dotted keys (`nmpc: {horizon: 20}` is
  /// `nmpc.horizon: 20`); a top-level `preset: NAME` is applied before the file's keys.
  void mergeYamlFile(const std::string& path);
  /// One `--set` argument, "key=value" (split at the first '=').
  void set(const std::string& key_equals_value);
  /// Sets `key` from its text; `where` prefixes any error ("--seed", "--vary controller", ...).
  void set(const std::string& key, const std::string& value, const std::string& where);

  bool getBool(const std::string& key) const override;
  long long getInt(const std::string& key) const override;
  double getDouble(const std::string& key) const override;
  /// The value of a kString, kPath or kEnum key.
  std::string getString(const std::string& key) const override;
  /// The canonical text of any key's value, as toYaml() writes it (strings unquoted).
  std::string text(const std::string& key) const override;

  /// The fully resolved scenario: every key, nested at the dots, in registry order, each with its
  /// doc as a comment, under a header comment naming `fieldtrack_version` (one comment line per
  /// line of it). Doubles are written by formatDoubleExact, so loading the text reproduces every
  /// value bit for bit.
  std::string toYaml(const std::string& fieldtrack_version) const;
  /// The same content as nested JSON (booleans, integers, numbers and strings).
  nlohmann::json toJson() const;

  /// For `fieldtrack keys`: one aligned row per key (name, type, unit, default, range or choices,
  /// doc), then the presets.
  static std::string keysTable();

 private:
  using Value = std::variant<bool, long long, double, std::string>;

  Scenario(std::vector<Value> values, std::uint64_t generation)
      : values_(std::move(values)), generation_(generation) {}
  const Value& valueOf(const std::string& key, const char* getter,
                       std::initializer_list<KeyType> types) const;
  void applyPresetAt(const std::string& name, const std::string& where);
  /// Overrides the keys of the stack `name`'s layer (a valid stack name).
  void applyStack(const std::string& name);
  /// Parses `text` for registry entry `index`; relative kPath values resolve against `base_dir`
  /// ("" = the working folder).
  void setFromText(std::size_t index, const std::string& text, const std::string& where,
                   const std::string& base_dir);

  std::vector<Value> values_;  ///< one per registry key, in registry order
  std::uint64_t generation_;   ///< of the registry the values belong to
};

}  // namespace ft
