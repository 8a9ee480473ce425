#pragma once
// The runs a batch consists of (docs/design.md, section 10): `seeds` seeds crossed with the
// discrete alternatives of the `--vary` comma lists, with the drawn `--vary` values of each seed.
//
// Run k (0-based) is seed index s = k / A and alternative a = k % A, A the number of alternatives:
// the alternatives of one seed sit next to each other, so that any contiguous slice (a shard)
// holds comparable work. Seed index s has the run seed deriveSeed(batch seed, "batch.run.<s>"),
// cut to 53 bits so that every JSON reader holds it exactly; every alternative of seed index s
// runs on that seed and on the same drawn values, each drawn from the stream
// RandomStream(run seed, "batch.vary.<key>"). The batch seed is the base scenario's `seed`.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiments/scenario.h"
#include "experiments/vary_spec.h"

namespace ft {

/// One discrete alternative: a value for every key of the comma lists.
struct Alternative {
  std::string label;  ///< "controller=nmpc" (several keys joined by ";"), or "base" without lists
  std::vector<std::pair<std::string, std::string>> settings;  ///< key, canonical value text
};

/// A contiguous range [begin, end) of run indices.
struct RunRange {
  int begin = 0, end = 0;
};

/// Most runs (seeds x alternatives) one batch may hold: every run is a child process and a run
/// directory, and the summary holds every run's metrics in memory; beyond this a batch is
/// several batches (or --shard slices of one on a cluster). Far below INT_MAX, so no count of
/// runs overflows an int.
inline constexpr int kMaxBatchRuns = 100000;

class BatchPlan {
 public:
  /// Parses the `--vary` arguments against `base` (ScenarioError naming the spec) and refuses a
  /// key varied twice. `seeds` in [1, kMaxBatchRuns]; ScenarioError naming --runs and --vary when
  /// seeds x alternatives exceeds kMaxBatchRuns (checked before the alternatives are built).
  /// @param faults a fault profile (fault_profile.h): every run's scenario gets the faults the
  ///        profile draws from its run seed, after the --vary settings.
  BatchPlan(Scenario base, int seeds, const std::vector<std::string>& vary_args,
            std::string faults = "none");

  const Scenario& base() const { return base_; }
  int seeds() const { return seeds_; }
  const std::vector<VarySpec>& specs() const { return specs_; }
  const std::vector<Alternative>& alternatives() const { return alternatives_; }
  std::uint64_t batchSeed() const;
  const std::string& faults() const { return faults_; }

  /// seeds() x alternatives().size().
  int runCount() const;
  int seedIndexOf(int run) const;
  int alternativeOf(int run) const;
  /// The run seed of seed index `seed_index` (below 2^53).
  long long seedOf(int seed_index) const;

  /// The keys that vary: those of the comma lists, then the drawn ones, in `--vary` order within
  /// each group. Columns of batch.csv.
  std::vector<std::string> variedKeys() const;
  /// The value of each variedKeys() entry in run `run`.
  std::vector<std::string> variedValues(int run) const;
  /// The resolved scenario of run `run`: base, run seed, alternative, drawn values, faults.
  Scenario scenarioOf(int run) const;

  /// Shard `index` (1-based) of `count`: the runs [floor((i-1) R / n), floor(i R / n)).
  RunRange shard(int index, int count) const;

 private:
  Scenario base_;
  int seeds_ = 0;
  std::vector<VarySpec> specs_;
  std::vector<Alternative> alternatives_;
  std::string faults_;
};

/// Parses "I/N" (1 <= I <= N); ScenarioError naming `--shard` otherwise.
std::pair<int, int> parseShard(const std::string& text);

}  // namespace ft
