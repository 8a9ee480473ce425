// Fuzz target: scenario files (Scenario::mergeYamlFile): the YAML parser, the walk over nested
// maps and every key's validation. Contract: a file is merged, and then the resolved scenario
// written back (toYaml) merges again to the same value of every key; or ScenarioError naming the
// file (its line and column where the parser gives one).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "experiments/scenario.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Built once: Scenario::defaults() resolves every key's default, most of an input's cost.
  static const ft::Scenario kDefaults = ft::Scenario::defaults();
  const std::string path = (ft::fuzz::scratchDir() / "scenario.yaml").string();
  ft::fuzz::writeInput(path, ft::fuzz::text(data, size));
  ft::Scenario merged = kDefaults;
  try {
    merged.mergeYamlFile(path);
  } catch (const ft::ScenarioError& e) {
    ft::fuzz::expectNamed(e.what(), path);
    ft::fuzz::expectNothingWritten({"scenario.yaml"});
    return 0;
  } catch (...) {
    ft::fuzz::broken("scenario file: not a ScenarioError",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  ft::fuzz::expectNothingWritten({"scenario.yaml"});

  // The resolved scenario replays: what toYaml() writes reads back to the same values.
  const std::string again = (ft::fuzz::scratchDir() / "resolved.yaml").string();
  ft::fuzz::writeInput(again, merged.toYaml("fuzz"));
  ft::Scenario replayed = kDefaults;
  try {
    replayed.mergeYamlFile(again);
  } catch (...) {
    ft::fuzz::broken("the resolved scenario does not read back",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  for (const ft::KeySpec& k : ft::scenarioKeys()) {
    if (replayed.text(k.name) != merged.text(k.name)) {
      ft::fuzz::broken("the resolved scenario reads back another value",
                       k.name + ": '" + merged.text(k.name) + "' became '" +
                           replayed.text(k.name) + "'");
    }
  }
  // The target's own file goes, so the next input's check sees only what its reader wrote.
  std::filesystem::remove(again);
  return 0;
}
