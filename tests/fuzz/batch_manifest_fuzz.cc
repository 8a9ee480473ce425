// Fuzz target: a batch directory's batch_manifest.json as `batch --merge` reads it
// (readBatchManifest, experiments/batch.h). Contract: a plan of at least one seed and one
// alternative; or ScenarioError naming the manifest, std::runtime_error naming it (unreadable,
// not JSON), or PluginError naming the plug-in it lists. Nothing is written. Runs in a scratch
// working folder (tests/fuzz/run_fuzzers.sh), so a plug-in path in the input finds no library.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "experiments/batch.h"
#include "experiments/plugin.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string dir = ft::fuzz::scratchDir().string();
  const std::string path = dir + "/batch_manifest.json";
  ft::fuzz::writeInput(path, ft::fuzz::text(data, size));
  try {
    const ft::BatchPlan plan = ft::readBatchManifest(dir);
    if (plan.seeds() < 1 || plan.alternatives().empty()) {
      ft::fuzz::broken("a plan of no seed or no alternative");
    }
  } catch (const ft::PluginError& e) {
    ft::fuzz::expectNamed(e.what(), "plug-in ");
  } catch (const std::runtime_error& e) {  // ScenarioError included
    ft::fuzz::expectNamed(e.what(), path);
  } catch (...) {
    ft::fuzz::broken("batch manifest: not a ScenarioError or runtime_error",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  ft::fuzz::expectNothingWritten({"batch_manifest.json"});
  return 0;
}
