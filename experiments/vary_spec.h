#pragma once
// What a batch varies from run to run: the `--vary key=SPEC` arguments
// (docs/design.md, section 10).
//
//   uniform(a,b)      a real value drawn uniformly from [a, b) for every run
//   normal(m,s)       a real value drawn from N(m, s^2), truncated to the key's range: a draw
//                     outside the range is drawn again, so every run's scenario is valid
//   choice(v1,v2,...) one of the values, each equally likely, drawn for every run
//   v1,v2,...         discrete alternatives: every alternative runs on every seed, so the
//                     alternatives of a comparison see the same seeds and the same drawn values
//   k1+k2=v1+w1,v2+w2 discrete alternatives that set several keys together (e.g.
//                     estimator+controller=mhe+nmpc,truth+stanley); values split at '+', so a
//                     number there is written without one (1e3, not 1e+3)
//
// Drawn values come from a stream derived from the run's seed and the key, so they are part of
// what the run's seed replays, and the same for every alternative of one seed.

#include <string>
#include <vector>

#include "engine/random.h"
#include "experiments/scenario.h"

namespace ft {

/// One parsed and validated `--vary` argument.
struct VarySpec {
  enum class Kind { kUniform, kNormal, kChoice, kAlternatives };

  std::string text;  ///< the argument as given, "key=SPEC"; names the spec in every message
  /// The scenario keys it varies: one, except for alternatives of several keys.
  std::vector<std::string> keys;
  Kind kind = Kind::kAlternatives;
  double a = 0.0;  ///< uniform: lower bound; normal: mean (in the key's unit)
  double b = 0.0;  ///< uniform: upper bound (excluded); normal: standard deviation
  /// choice: the values, one per entry; alternatives: one entry per alternative in the order
  /// given, each with a value per key. Canonical text (as Scenario::text() writes it), each
  /// checked against its key's type and range.
  std::vector<std::vector<std::string>> values;

  /// True for uniform, normal and choice: a value drawn per run; false for alternatives.
  bool isDrawn() const { return kind != Kind::kAlternatives; }
};

/// Parses "key=SPEC" and checks it against the registry and `base`: the key exists and is not
/// `seed` (the batch derives each run's seed), uniform and normal vary a real-valued key, bounds
/// and values are of the key's type and in its range, a < b, s > 0, no value listed twice.
/// Throws ScenarioError whose where() is "--vary key=SPEC".
VarySpec parseVarySpec(const std::string& key_equals_spec, const Scenario& base);

/// Draws the value of a drawn spec (uniform, normal or choice) for one run: canonical text that
/// Scenario::set() accepts. `stream` is the run's stream for this key.
std::string drawVaryValue(const VarySpec& spec, RandomStream& stream);

}  // namespace ft
