// The backtracking line search on a one-dimensional quadratic, f(x) = (x - 1)^2 from x = 0, where
// the accepted length is known exactly.
#include "engine/ocp/line_search.h"

#include <gtest/gtest.h>

#include <vector>

namespace ft::ocp {
namespace {

double f(double x) { return (x - 1.0) * (x - 1.0); }

constexpr double kNoRounding = 0.0;

TEST(BacktrackingLineSearch, TakesTheFullStepWhenItDescends) {
  const LineSearchResult r =
      backtrackingLineSearch(f(0.0), kNoRounding, [](double alpha) { return f(alpha * 1.0); });
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.alpha, 1.0);
  EXPECT_EQ(r.cost, 0.0);
}

TEST(BacktrackingLineSearch, HalvesAnOvershootingStep) {
  // d = 3: x = 3 costs 4 > 1, x = 1.5 costs 0.25.
  std::vector<double> tried;
  const LineSearchResult r = backtrackingLineSearch(f(0.0), kNoRounding, [&](double alpha) {
    tried.push_back(alpha);
    return f(alpha * 3.0);
  });
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.alpha, 0.5);
  EXPECT_EQ(r.cost, 0.25);
  EXPECT_EQ(tried, (std::vector<double>{1.0, 0.5}));  // the last call is at the accepted length
}

TEST(BacktrackingLineSearch, FailsInsteadOfTakingAnAscentStep) {
  int calls = 0;
  const LineSearchResult r = backtrackingLineSearch(f(0.0), kNoRounding, [&](double alpha) {
    ++calls;
    return f(-alpha);  // d = -1 points uphill for every length
  });
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.cost, f(0.0));
  EXPECT_EQ(calls, kLineSearchMaxSteps);
}

TEST(BacktrackingLineSearch, AcceptsAnIncreaseBelowTheRoundingLevel) {
  constexpr double kRounding = 1e-12;
  const double cost0 = 2.0;
  const LineSearchResult at_rounding = backtrackingLineSearch(
      cost0, kRounding, [&](double) { return cost0 * (1.0 + 0.5 * kRounding); });
  EXPECT_TRUE(at_rounding.accepted);
  EXPECT_EQ(at_rounding.alpha, 1.0);
  const LineSearchResult above = backtrackingLineSearch(
      cost0, kRounding, [&](double) { return cost0 * (1.0 + 2.0 * kRounding); });
  EXPECT_FALSE(above.accepted);
}

}  // namespace
}  // namespace ft::ocp
