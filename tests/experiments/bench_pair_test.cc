// pairRatios: the per-round ratio A/B of each phase statistic, and its median over the rounds.
#include "experiments/bench_pair.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace {

nlohmann::json benchJson(double p50, bool with_extra_phase) {
  nlohmann::json s = {{"mean", p50}, {"p50", p50}, {"p99", 2 * p50}, {"max", 4 * p50}};
  nlohmann::json j;
  j["timing_us"]["nmpc_feedback"] = s;
  if (with_extra_phase) j["timing_us"]["whole_step"] = s;
  return j;
}

TEST(BenchPair, RatioIsTheMedianOverRoundsOfPerRoundRatios) {
  // Rounds: A/B = 2/1, 12/2, 3/1 -> ratios 2, 6, 3 -> median 3 (not the ratio of medians 3/1).
  const std::vector<nlohmann::json> a = {benchJson(2, true), benchJson(12, true),
                                         benchJson(3, true)};
  const std::vector<nlohmann::json> b = {benchJson(1, false), benchJson(2, false),
                                         benchJson(1, false)};
  const nlohmann::ordered_json r = ft::pairRatios(a, b);
  for (const char* q : {"mean", "p50", "p99", "max"})
    EXPECT_DOUBLE_EQ(r["nmpc_feedback"][q]["ratio"].get<double>(), 3.0) << q;
  EXPECT_DOUBLE_EQ(r["nmpc_feedback"]["p50"]["a"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(r["nmpc_feedback"]["p99"]["b"].get<double>(), 2.0);
  // A phase that only one side reports (an older build without it) has no ratio.
  EXPECT_FALSE(r.contains("whole_step"));
}

TEST(BenchPair, EvenRoundCountTakesTheMeanOfTheMiddleTwo) {
  const std::vector<nlohmann::json> a = {benchJson(1, false), benchJson(4, false)};
  const std::vector<nlohmann::json> b = {benchJson(1, false), benchJson(1, false)};
  EXPECT_DOUBLE_EQ(ft::pairRatios(a, b)["nmpc_feedback"]["p50"]["ratio"].get<double>(), 2.5);
}

TEST(BenchPair, RoundCountsMustAgree) {
  EXPECT_THROW(ft::pairRatios({benchJson(1, false)}, {}), std::invalid_argument);
  EXPECT_THROW(ft::pairRatios({}, {}), std::invalid_argument);
}

}  // namespace
