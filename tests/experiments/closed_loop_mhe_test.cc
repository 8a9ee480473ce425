// Closed-loop statements: MHE-NMPC on the kinematic plant with true slip kappa = 0.9,
// mu = 0.8 and the paper's sensor noise, over 10 seeds.
#include <gtest/gtest.h>

#include <algorithm>

#include "experiments/run.h"

namespace ft {
namespace {

constexpr int kSeeds = 10;
constexpr double kPaperMheStripMedian_m = 0.0625;

Scenario paperSlip(int seed, bool fixed_params) {
  Scenario sc = Scenario::fromPreset("kinematic");
  sc.set("estimator", "mhe", "test");
  sc.set("kinematic.kappa", "0.9", "test");
  sc.set("kinematic.mu", "0.8", "test");
  sc.set("seed", std::to_string(seed), "test");
  sc.set("nmpc.fixed_params", fixed_params ? "true" : "false", "test");
  return sc;
}

TEST(ClosedLoopMhe, MedianStripMeanIsThePaperDesignsAndTheAblationIsWorseOnEverySeed) {
  std::vector<double> adaptive, fixed;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunResult a = runScenario(paperSlip(seed, false));
    const RunResult f = runScenario(paperSlip(seed, true));
    adaptive.push_back(a.metrics.time_error_true.strips.mean);
    fixed.push_back(f.metrics.time_error_true.strips.mean);
    EXPECT_LT(a.metrics.time_error_true.strips.mean, f.metrics.time_error_true.strips.mean)
        << "seed " << seed;
    EXPECT_LT(a.metrics.time_error_true.headlands.mean, f.metrics.time_error_true.headlands.mean)
        << "seed " << seed;
    EXPECT_EQ(a.metrics.param_bound_violations, 0) << "seed " << seed;
    EXPECT_FALSE(a.metrics.safe_stop) << "seed " << seed;
  }
  std::sort(adaptive.begin(), adaptive.end());
  std::sort(fixed.begin(), fixed.end());
  std::cout << "median strip mean: MHE-NMPC " << adaptive[kSeeds / 2] << " m, fixed-parameter "
            << fixed[kSeeds / 2] << " m\n";
  // 0.062 m, accepted as the paper design's figure with its pinned weights and sensors, asserted
  // at that precision.
  EXPECT_LT(adaptive[kSeeds / 2], kPaperMheStripMedian_m);
}

}  // namespace
}  // namespace ft
