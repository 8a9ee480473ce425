// Fuzz target: `--set key=value` (Scenario::set), every key's parser and range check. Contract:
// the value is set, and its canonical text (Scenario::text) sets the same value again; or
// ScenarioError whose where() is "--set".

#include <cstddef>
#include <cstdint>
#include <string>

#include "experiments/scenario.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Built once: Scenario::defaults() resolves every key's default, most of an input's cost.
  static const ft::Scenario kDefaults = ft::Scenario::defaults();
  const std::string arg = ft::fuzz::text(data, size);
  ft::Scenario sc = kDefaults;
  try {
    sc.set(arg);
  } catch (const ft::ScenarioError& e) {
    if (e.where() != "--set") ft::fuzz::broken("a --set error not at '--set'", e.what());
    return 0;
  } catch (...) {
    ft::fuzz::broken("--set: not a ScenarioError", ft::fuzz::unexpected(std::current_exception()));
  }
  const std::string key = arg.substr(0, arg.find('='));
  ft::Scenario again = kDefaults;
  try {
    again.set(key, sc.text(key), "--set");
  } catch (...) {
    ft::fuzz::broken("a value's canonical text is refused",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  if (again.text(key) != sc.text(key)) {
    ft::fuzz::broken("a value's canonical text sets another value",
                     key + ": '" + sc.text(key) + "' became '" + again.text(key) + "'");
  }
  return 0;
}
