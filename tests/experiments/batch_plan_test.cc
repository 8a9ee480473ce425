// The runs of a batch: run seeds derived from the batch seed and the seed index, alternatives
// crossed with the seeds on the same conditions, and shards that partition the runs.
#include "experiments/batch_plan.h"

#include <gtest/gtest.h>

#include <set>

namespace ft {
namespace {

Scenario withSeed(long long seed) {
  Scenario sc = Scenario::defaults();
  sc.set("seed", std::to_string(seed), "test");
  return sc;
}

TEST(BatchPlan, RunSeedsAreDistinctBelow2To53AndRecordedInTheRunScenario) {
  const BatchPlan plan(withSeed(5), 50, {});
  std::set<long long> seeds;
  for (int k = 0; k < plan.runCount(); ++k) {
    const long long s = plan.seedOf(plan.seedIndexOf(k));
    EXPECT_GE(s, 0);
    EXPECT_LT(s, 1LL << 53);
    EXPECT_EQ(plan.scenarioOf(k).getInt("seed"), s);
    seeds.insert(s);
  }
  EXPECT_EQ(seeds.size(), 50u);
}

// --runs 10000000 with 215 alternatives once printed "-2144967296 runs" (int overflow).
TEST(BatchPlan, ARunCountBeyondTheCapIsRefusedBeforeItOverflows) {
  std::string values = "0";
  for (int v = 1; v <= 214; ++v) values += "," + std::to_string(v);
  try {
    const BatchPlan plan(withSeed(1), 10000000, {});
    ADD_FAILURE() << "no error for 10000000 seeds";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("expected 1 to 100000 runs, found 10000000"),
              std::string::npos)
        << e.what();
  }
  try {
    const BatchPlan plan(withSeed(1), kMaxBatchRuns, {"nmpc.weight_x=" + values});
    ADD_FAILURE() << "no error for " << kMaxBatchRuns << " x 215 runs";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--runs 100000 x 215 (--vary nmpc.weight_x) is more than "
                                         "100000 runs"),
              std::string::npos)
        << e.what();
  }
  const BatchPlan at_cap(withSeed(1), kMaxBatchRuns / 215, {"nmpc.weight_x=" + values});
  EXPECT_EQ(at_cap.runCount(), kMaxBatchRuns / 215 * 215);
  EXPECT_EQ(at_cap.shard(4, 4).end, at_cap.runCount());
}

TEST(BatchPlan, RunSeedsFollowTheBatchSeed) {
  const BatchPlan a(withSeed(5), 3, {}), b(withSeed(5), 3, {}), c(withSeed(6), 3, {});
  EXPECT_EQ(a.seedOf(2), b.seedOf(2));
  EXPECT_NE(a.seedOf(2), c.seedOf(2));
  EXPECT_EQ(a.batchSeed(), 5u);
}

TEST(BatchPlan, AlternativesAreCrossedAndShareSeedsAndDrawnValues) {
  const BatchPlan plan(withSeed(1), 4,
                       {"controller=nmpc,pure_pursuit", "kinematic.kappa=uniform(0.6,0.9)",
                        "reference.speed_mps=1,1.5,2"});
  ASSERT_EQ(plan.alternatives().size(), 6u);
  EXPECT_EQ(plan.alternatives()[0].label, "controller=nmpc;reference.speed_mps=1");
  EXPECT_EQ(plan.alternatives()[5].label, "controller=pure_pursuit;reference.speed_mps=2");
  EXPECT_EQ(plan.runCount(), 24);
  EXPECT_EQ(plan.variedKeys(),
            (std::vector<std::string>{"controller", "reference.speed_mps", "kinematic.kappa"}));
  std::set<std::string> kappas;
  for (int s = 0; s < plan.seeds(); ++s) {
    const std::string kappa = plan.scenarioOf(s * 6).text("kinematic.kappa");
    kappas.insert(kappa);
    for (int a = 0; a < 6; ++a) {
      const int k = s * 6 + a;
      EXPECT_EQ(plan.seedIndexOf(k), s);
      EXPECT_EQ(plan.alternativeOf(k), a);
      const Scenario sc = plan.scenarioOf(k);
      EXPECT_EQ(sc.getInt("seed"), plan.seedOf(s));
      EXPECT_EQ(sc.text("kinematic.kappa"), kappa) << "run " << k;
      for (const auto& [key, value] : plan.alternatives()[a].settings) {
        EXPECT_EQ(sc.text(key), value);
      }
    }
  }
  EXPECT_EQ(kappas.size(), 4u);  // each seed its own draw
}

TEST(BatchPlan, WithoutListsThereIsOneBaseAlternative) {
  const BatchPlan plan(withSeed(1), 3, {"soil=choice(dry,mud)"});
  ASSERT_EQ(plan.alternatives().size(), 1u);
  EXPECT_EQ(plan.alternatives()[0].label, "base");
  EXPECT_EQ(plan.runCount(), 3);
}

TEST(BatchPlan, AKeyVariedTwiceIsRefused) {
  try {
    BatchPlan(withSeed(1), 3, {"controller=nmpc,stanley", "controller=choice(nmpc,stanley)"});
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("varied twice"), std::string::npos) << e.what();
  }
}

TEST(BatchPlan, ShardsPartitionTheRunsInContiguousSlices) {
  for (int seeds : {1, 5, 7, 100}) {
    const BatchPlan plan(withSeed(1), seeds, {"controller=nmpc,stanley"});
    for (int n : {1, 2, 3, 8, 250}) {
      int next = 0;
      for (int i = 1; i <= n; ++i) {
        const RunRange r = plan.shard(i, n);
        EXPECT_EQ(r.begin, next) << seeds << " seeds, shard " << i << "/" << n;
        EXPECT_GE(r.end, r.begin);
        EXPECT_LE(r.end - r.begin, (plan.runCount() + n - 1) / n);
        next = r.end;
      }
      EXPECT_EQ(next, plan.runCount());
    }
  }
}

TEST(BatchPlan, ShardTextIsIOfN) {
  EXPECT_EQ(parseShard("2/4"), std::make_pair(2, 4));
  EXPECT_EQ(parseShard("1/1"), std::make_pair(1, 1));
  for (const char* bad : {"0/3", "4/3", "a/b", "3", "1/", "/2", "1/2x", "-1/2"}) {
    EXPECT_THROW(parseShard(bad), ScenarioError) << bad;
  }
}

}  // namespace
}  // namespace ft
