// What a batch reports: paired differences on the same seeds counted the right way round for each
// metric, distributions over the ok runs only, and batch.csv's exact numbers and empty nulls.
#include "experiments/batch_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <unistd.h>

namespace ft {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t metricIndex(const std::string& name) {
  const auto& m = headlineMetrics();
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (name == m[i].name) return i;
  }
  ADD_FAILURE() << "no metric " << name;
  return 0;
}

/// Two alternatives on five seeds; `a` and `b` give one metric per seed index.
std::vector<RunRecord> records(const BatchPlan& plan, const std::string& metric,
                               const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<RunRecord> out;
  for (int k = 0; k < plan.runCount(); ++k) {
    RunRecord r;
    r.index = k;
    r.seed_index = plan.seedIndexOf(k);
    r.alternative = plan.alternativeOf(k);
    r.seed = plan.seedOf(r.seed_index);
    r.varied_values = plan.variedValues(k);
    r.status = RunStatus::kOk;
    r.metrics.assign(headlineMetrics().size(), kNaN);
    r.metrics[metricIndex(metric)] = (r.alternative == 0 ? a : b)[r.seed_index];
    out.push_back(r);
  }
  return out;
}

BatchPlan twoAlternatives() {
  return BatchPlan(Scenario::defaults(), 5, {"controller=nmpc,pure_pursuit"});
}

TEST(BatchSummary, PairedDifferencesCountTheBetterSidePerSeed) {
  const BatchPlan plan = twoAlternatives();
  const auto recs = records(plan, "time_error_true_strips_mean_m", {0.1, 0.2, 0.3, 0.4, 0.9},
                            {0.2, 0.3, 0.4, 0.5, 0.5});
  const auto j = batchSummaryJson(plan, recs);
  ASSERT_EQ(j["paired"].size(), 1u);
  const auto& p = j["paired"][0]["metrics"]["time_error_true_strips_mean_m"];
  EXPECT_EQ(p["pairs"], 5);
  EXPECT_EQ(p["a_better"], 4);
  EXPECT_EQ(p["b_better"], 1);
  EXPECT_EQ(p["ties"], 0);
  EXPECT_NEAR(p["median_difference"].get<double>(), -0.1, 1e-12);
  EXPECT_LE(p["median_difference_ci95"][0].get<double>(), -0.1 + 1e-12);
  EXPECT_GE(p["median_difference_ci95"][1].get<double>(), -0.1 - 1e-12);
}

TEST(BatchSummary, HigherIsBetterForTheRealtimeFactor) {
  const BatchPlan plan = twoAlternatives();
  const auto recs = records(plan, "realtime_factor", {10, 10, 10, 10, 10}, {20, 20, 20, 5, 10});
  const auto j = batchSummaryJson(plan, recs);
  const auto& p = j["paired"][0]["metrics"]["realtime_factor"];
  EXPECT_EQ(p["a_better"], 1);
  EXPECT_EQ(p["b_better"], 3);
  EXPECT_EQ(p["ties"], 1);
}

TEST(BatchSummary, FailedRunsAndNullsAreLeftOutOfTheDistributions) {
  const BatchPlan plan = twoAlternatives();
  auto recs = records(plan, "kappa_rmse", {0.1, 0.2, kNaN, 0.4, 0.5}, {1, 1, 1, 1, 1});
  recs[8].status = RunStatus::kFailed;  // seed index 4 of alternative 0
  recs[8].failure = "signal 11 (SIGSEGV)";
  const auto j = batchSummaryJson(plan, recs);
  const auto& m = j["alternatives"][0]["metrics"]["kappa_rmse"];
  EXPECT_EQ(m["n"], 3);
  EXPECT_NEAR(m["mean"].get<double>(), (0.1 + 0.2 + 0.4) / 3, 1e-12);
  EXPECT_NEAR(m["median"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(m["max"].get<double>(), 0.4, 1e-12);
  EXPECT_EQ(j["alternatives"][0]["failed"], 1);
  EXPECT_EQ(j["runs"]["failed"], 1);
  ASSERT_EQ(j["failed_runs"].size(), 1u);
  EXPECT_EQ(j["failed_runs"][0]["index"], 8);
  EXPECT_TRUE(j["alternatives"][1]["metrics"]["time_error_true_all_mean_m"]["mean"].is_null());
  EXPECT_EQ(j["paired"][0]["metrics"]["kappa_rmse"]["pairs"], 3);
}

TEST(BatchSummary, AFailedRunsEmptyOrMissingReasonReadsAsNoReasonGiven) {
  // A failed run's reason comes from its failure.json; an empty string says no more than a
  // missing key, and the batch must not report a failure without words.
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("ft_batch_summary_reason_" + std::to_string(::getpid()));
  const BatchPlan plan(Scenario::defaults(), 1, {});
  const fs::path run = batchRunDir(dir.string(), 0);
  fs::create_directories(run);
  const std::pair<const char*, const char*> cases[] = {
      {R"({"index": 0, "status": "failed", "reason": ""})", "(failure.json gives no reason)"},
      {R"({"index": 0, "status": "failed"})", "(failure.json gives no reason)"},
      {R"({"index": 0, "status": "failed", "reason": 3})", "(failure.json gives no reason)"},
      {R"({"index": 0, "status": "failed", "reason": "diverged"})", "diverged"}};
  for (const auto& [text, expected] : cases) {
    std::ofstream(run / "failure.json") << text;
    const RunRecord r = readRunRecord(plan, dir.string(), 0);
    EXPECT_EQ(r.status, RunStatus::kFailed) << text;
    EXPECT_EQ(r.failure, expected) << text;
  }
  fs::remove_all(dir);
}

TEST(BatchSummary, ABatchWithACrashedRunIsNotComplete) {
  const BatchPlan plan = twoAlternatives();
  auto recs = records(plan, "kappa_rmse", {0.1, 0.2, 0.3, 0.4, 0.5}, {1, 1, 1, 1, 1});
  EXPECT_TRUE(batchSummaryJson(plan, recs)["complete"].get<bool>());
  recs[3].status = RunStatus::kFailed;
  recs[3].failure = "signal 11 (SIGSEGV)";
  EXPECT_FALSE(batchSummaryJson(plan, recs)["complete"].get<bool>());
}

// 215 alternatives made 23,005 pairs, each a bootstrap: the summary ran for minutes.
TEST(BatchSummary, PairsAreOmittedAndSaidSoBeyondTheirCap) {
  std::string values = "0";
  for (int v = 1; v <= kMaxPairedAlternatives; ++v) values += "," + std::to_string(v);
  const BatchPlan plan(Scenario::defaults(), 2, {"nmpc.weight_x=" + values});
  ASSERT_EQ(plan.alternatives().size(), static_cast<std::size_t>(kMaxPairedAlternatives + 1));
  const auto recs = records(plan, "kappa_rmse", {0.1, 0.2}, {0.3, 0.4});
  const auto j = batchSummaryJson(plan, recs);
  EXPECT_TRUE(j["paired"].empty());
  EXPECT_EQ(j["paired_omitted"], std::to_string(kMaxPairedAlternatives + 1) +
                                     " alternatives: pairs are compared for at most " +
                                     std::to_string(kMaxPairedAlternatives));
  const BatchPlan at_cap(Scenario::defaults(), 2,
                         {"nmpc.weight_x=" + values.substr(0, values.rfind(','))});
  const auto k = batchSummaryJson(at_cap, records(at_cap, "kappa_rmse", {0.1, 0.2}, {0.3, 0.4}));
  EXPECT_EQ(k["paired"].size(),
            static_cast<std::size_t>(kMaxPairedAlternatives * (kMaxPairedAlternatives - 1) / 2));
  EXPECT_FALSE(k.contains("paired_omitted"));
}

TEST(BatchSummary, SummaryIsDeterministic) {
  const BatchPlan plan = twoAlternatives();
  const auto recs = records(plan, "kappa_rmse", {0.1, 0.2, 0.3, 0.4, 0.5}, {1, 2, 3, 4, 5});
  EXPECT_EQ(batchSummaryJson(plan, recs).dump(), batchSummaryJson(plan, recs).dump());
}

TEST(BatchSummary, CsvHasARowPerRunExactNumbersAndEmptyNulls) {
  const BatchPlan plan = twoAlternatives();
  auto recs = records(plan, "kappa_rmse", {0.1, 0.2, 0.3, 0.4, 0.5}, {1, 2, 3, 4, 5});
  recs[1].status = RunStatus::kFailed;
  recs[1].failure = "exit status 2: bad, really";
  const std::string csv = batchCsv(plan, recs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 11);
  EXPECT_EQ(csv.rfind("index,seed_index,seed,alternative,controller,status,failure,", 0), 0u);
  EXPECT_NE(csv.find("\n0,0," + std::to_string(plan.seedOf(0)) +
                     ",controller=nmpc,nmpc,ok,,,,,,,,,,,0.1,,,\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find(",failed,\"exit status 2: bad, really\","), std::string::npos) << csv;
}

}  // namespace
}  // namespace ft
