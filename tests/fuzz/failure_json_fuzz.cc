// Fuzz target: a failed batch run's failure.json as the batch summary reads it (readRunRecord,
// experiments/batch_summary.h). Contract: the run reads as failed with a reason (the file's, or
// "(failure.json gives no reason)"); or std::runtime_error "PATH: not valid JSON: ..." naming the
// file. Nothing is written.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "experiments/batch_plan.h"
#include "experiments/batch_summary.h"
#include "experiments/scenario.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ft::BatchPlan plan(ft::Scenario::defaults(), 1, {});
  const std::string batch_dir = ft::fuzz::scratchDir().string();
  const std::string path = ft::batchRunDir(batch_dir, 0) + "/failure.json";
  ft::fuzz::writeInput(path, ft::fuzz::text(data, size));
  const std::set<std::string> inputs = {"runs", "runs/0", "runs/0/failure.json"};
  try {
    const ft::RunRecord r = ft::readRunRecord(plan, batch_dir, 0);
    if (r.status != ft::RunStatus::kFailed) ft::fuzz::broken("a run with failure.json not failed");
    if (r.failure.empty()) ft::fuzz::broken("a failed run without a reason");
  } catch (const std::runtime_error& e) {
    ft::fuzz::expectNamed(e.what(), path);
  } catch (...) {
    ft::fuzz::broken("failure.json: not a runtime_error",
                     ft::fuzz::unexpected(std::current_exception()));
  }
  ft::fuzz::expectNothingWritten(inputs);
  return 0;
}
