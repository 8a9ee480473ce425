#pragma once
// `fieldtrack bench --pair OTHER`: two builds timed in one run. Each round runs `bench --json` of
// this executable (A) and of OTHER (B) as child processes, one after the other, the order
// alternating from round to round (AB, BA, AB, ...), on the same scenario and sample count; a
// phase's ratio A/B is taken in each round and the median over the rounds is the claim. Only
// such a ratio means anything on a machine whose speed changes from minute to minute
// (docs/design.md, "The benchmark").

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace ft {

struct BenchPairOptions {
  std::string binary_a;                 ///< this fieldtrack
  std::string binary_b;                 ///< the other one (--pair)
  std::vector<std::string> bench_args;  ///< after `bench --json`: scenario options, --samples
  int rounds = 5;                       ///< >= 1
};

/// The ratio A/B of each phase's mean, p50, p99 and max, as the median over the rounds, for the
/// phases both sides report. `a` and `b` are the rounds' `bench --json` objects, in round order.
/// Throws std::invalid_argument where the two lists differ in length or are empty.
nlohmann::ordered_json pairRatios(const std::vector<nlohmann::json>& a,
                                  const std::vector<nlohmann::json>& b);

/// Runs the rounds. Throws std::runtime_error naming the binary where a child fails or prints
/// something other than one JSON object.
nlohmann::ordered_json benchPair(const BenchPairOptions& options);

/// The terminal table of a benchPair() object.
std::string benchPairReport(const nlohmann::ordered_json& j);

}  // namespace ft
