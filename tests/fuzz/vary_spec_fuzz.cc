// Fuzz target: `--vary key=SPEC` (parseVarySpec, experiments/vary_spec.h). Contract: the spec
// parses, and every value it can give a run (each alternative, and drawn values from a few
// streams) is accepted by Scenario::set; or ScenarioError whose where() is "--vary key=SPEC", from
// the parser or from a truncated normal that finds no value in its key's range.

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/random.h"
#include "experiments/scenario.h"
#include "experiments/vary_spec.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// Built once: Scenario::defaults() resolves every key's default, most of an input's cost.
const ft::Scenario kDefaults = ft::Scenario::defaults();

void expectAccepted(const ft::VarySpec& spec, const std::string& key, const std::string& value) {
  ft::Scenario sc = kDefaults;
  try {
    sc.set(key, value, "--vary " + spec.text);
  } catch (...) {
    ft::fuzz::broken("a --vary value that the scenario refuses",
                     spec.text + " gave " + key + "=" + value + ": " +
                         ft::fuzz::unexpected(std::current_exception()));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string arg = ft::fuzz::text(data, size);
  static const ft::Scenario& base = kDefaults;
  ft::VarySpec spec;
  try {
    spec = ft::parseVarySpec(arg, base);
  } catch (const ft::ScenarioError& e) {
    if (e.where() != "--vary " + arg) ft::fuzz::broken("a --vary error not naming the spec", e.what());
    return 0;
  } catch (...) {
    ft::fuzz::broken("--vary: not a ScenarioError", ft::fuzz::unexpected(std::current_exception()));
  }
  if (spec.keys.empty()) ft::fuzz::broken("a --vary spec of no key", arg);
  if (spec.isDrawn()) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      ft::RandomStream stream(seed, "batch.vary." + spec.keys.front());
      std::string value;
      try {
        value = ft::drawVaryValue(spec, stream);
      } catch (const ft::ScenarioError& e) {  // normal(m,s) whose range holds almost nothing
        if (e.where() != "--vary " + arg) ft::fuzz::broken("a draw error not naming the spec", e.what());
        return 0;
      } catch (...) {
        ft::fuzz::broken("a draw: not a ScenarioError",
                         ft::fuzz::unexpected(std::current_exception()));
      }
      expectAccepted(spec, spec.keys.front(), value);
    }
    return 0;
  }
  for (const auto& alternative : spec.values) {
    if (alternative.size() != spec.keys.size()) {
      ft::fuzz::broken("an alternative without a value per key", arg);
    }
    for (std::size_t i = 0; i < spec.keys.size(); ++i) {
      expectAccepted(spec, spec.keys[i], alternative[i]);
    }
  }
  return 0;
}
