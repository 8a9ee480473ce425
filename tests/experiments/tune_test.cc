// `fieldtrack tune`'s coordinate search: it says whether it finished, and a finished search has
// no improving step left.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "experiments/run.h"
#include "experiments/tune.h"

namespace ft {
namespace {

constexpr char kKey[] = "tracker.steer_gain_1ps";

// Pure pursuit on the kinematic plant with the true state (a run of the paper's pattern takes
// tens of milliseconds), its steering gain started at a quarter of the default.
Scenario cheapPursuit() {
  Scenario sc = Scenario::defaults();
  sc.set("plant", "kinematic", "test");
  sc.set("estimator", "truth", "test");
  sc.set("controller", "pure_pursuit", "test");
  sc.set(kKey, "1.25", "test");
  return sc;
}

TEST(Tune, AConvergedSearchHasNoImprovingStepLeft) {
  const Scenario base = cheapPursuit();
  const TuneResult r = tuneController(base, 1, 30, {kKey});
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.gains.size(), 1u);
  EXPECT_LT(r.objective_m, r.initial_objective_m);
  // One key: every sweep but the last accepted exactly one move, each from where the last ended.
  EXPECT_EQ(r.rounds, static_cast<int>(r.moves.size()) + 1);
  ASSERT_FALSE(r.moves.empty());
  EXPECT_EQ(r.moves.front().objective_before_m, r.initial_objective_m);
  for (std::size_t i = 1; i < r.moves.size(); ++i) {
    EXPECT_EQ(r.moves[i].from, r.moves[i - 1].to);
    EXPECT_EQ(r.moves[i].objective_before_m, r.moves[i - 1].objective_after_m);
  }
  EXPECT_EQ(r.moves.back().to, r.gains[0].second);
  EXPECT_EQ(r.moves.back().objective_after_m, r.objective_m);
  for (const double f : {std::sqrt(2.0), 1.0 / std::sqrt(2.0)}) {
    Scenario trial = base;
    trial.set(kKey, formatDoubleExact(r.gains[0].second * f), "test");
    EXPECT_GE(tuneObjective(trial, 1), r.objective_m) << "factor " << f;
  }
}

TEST(Tune, ASearchStoppedByItsRoundsWhileMovingSaysSo) {
  const TuneResult r = tuneController(cheapPursuit(), 1, 1, {kKey});
  EXPECT_EQ(r.rounds, 1);
  ASSERT_EQ(r.moves.size(), 1u) << "the first sweep from a quarter of the default gain must move";
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.objective_m, r.initial_objective_m);
}

}  // namespace
}  // namespace ft
