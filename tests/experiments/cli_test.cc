// The command line's contract (docs/design.md, section 10): bad input gets a clear error naming
// what was wrong and where, a non-zero exit, and nothing misleading written.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "experiments/scenario.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;
};

Result fieldtrack(const std::string& args) {
  const std::string cmd = std::string(FIELDTRACK_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  return d;
}

TEST(Cli, UnknownKeyIsNamedWithASuggestionAndNothingIsWritten) {
  const fs::path out = tempDir("ft_cli_unknown");
  const Result r = fieldtrack("run --set nmpc.horizn=10 --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("unknown key 'nmpc.horizn'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nmpc.horizon"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, NegativeSeedIsRejectedLikeTheSeedKey) {
  const fs::path out = tempDir("ft_cli_seed");
  const Result r = fieldtrack("run --seed -5 --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("'seed'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-5"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, OutOfRangeValueNamesTheKeyAndTheRange) {
  const fs::path out = tempDir("ft_cli_range");
  const Result r = fieldtrack("run --set nmpc.horizon=100 --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nmpc.horizon"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[2, 60]"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// Weights in the path frame need one weight for x and y: the error names both keys and values.
TEST(Cli, ALateralWeightFactorWithUnequalPositionWeightsNamesBothKeys) {
  const fs::path out = tempDir("ft_cli_lateral");
  const Result r = fieldtrack(
      "run --set nmpc.lateral_weight_factor=4 --set nmpc.weight_y=2 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nmpc.weight_y must equal nmpc.weight_x (1)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("nmpc.lateral_weight_factor"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // With the factor at 1 the paper's D may weight x and y apart.
  EXPECT_EQ(
      fieldtrack("run --set nmpc.weight_y=2 --set duration_s=5 --out " + out.string()).exit_code,
      0);
}

// `tune --keys`: a key that is not there, or that the search cannot scale, is named before any
// run; the keys given are the ones searched.
TEST(Cli, TuneKeysAreCheckedAndAreTheOnesSearched) {
  const Result unknown = fieldtrack("tune --keys nmpc.weight_u1,nmpc.horizn");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown key 'nmpc.horizn'"), std::string::npos) << unknown.output;
  const Result integer = fieldtrack("tune --keys nmpc.horizon");
  EXPECT_EQ(integer.exit_code, 2) << integer.output;
  EXPECT_NE(integer.output.find("'nmpc.horizon' is not a real-valued key"), std::string::npos)
      << integer.output;
  const Result zero = fieldtrack("tune --set speed_loop.gain=0 --keys speed_loop.gain");
  EXPECT_EQ(zero.exit_code, 2) << zero.output;
  EXPECT_NE(zero.output.find("'speed_loop.gain' is 0"), std::string::npos) << zero.output;
  const Result r = fieldtrack(
      "tune --set controller=nmpc --set duration_s=20 --seeds 1 --rounds 1 --keys "
      "nmpc.lateral_weight_factor");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--set nmpc.lateral_weight_factor="), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("nmpc.weight_u"), std::string::npos) << r.output;
  // It says how far the search went and whether it finished.
  EXPECT_NE(r.output.find("evaluations, 1 round\n"), std::string::npos) << r.output;
  const bool converged = r.output.find("  converged: no step of any gain") != std::string::npos;
  const bool cut_off = r.output.find("  not converged: stopped at --rounds 1") != std::string::npos;
  EXPECT_NE(converged, cut_off) << r.output;
}

// `tune --json`: the search's budget and outcome with the scenario it started from.
TEST(Cli, TuneJsonRecordsTheSearchAndItsScenario) {
  const Result r = fieldtrack(
      "tune --json --set plant=kinematic --set estimator=truth --set controller=pure_pursuit "
      "--set tracker.steer_gain_1ps=1.25 --seed 4 --seeds 2 --rounds 2 --keys "
      "tracker.steer_gain_1ps");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j.at("controller"), "pure_pursuit");
  EXPECT_EQ(j.at("seeds"), 2);
  EXPECT_EQ(j.at("first_seed"), 4);
  EXPECT_EQ(j.at("max_rounds"), 2);
  const int rounds = j.at("rounds");
  EXPECT_GE(rounds, 1);
  EXPECT_LE(rounds, 2);
  const nlohmann::json& moves = j.at("moves");
  // With one key a sweep moves it once or not at all; the search converged only if its last
  // sweep did not move.
  EXPECT_EQ(j.at("converged").get<bool>(), static_cast<int>(moves.size()) < rounds);
  ASSERT_FALSE(moves.empty()) << "from a quarter of the default gain the first sweep moves";
  EXPECT_EQ(moves.back().at("to").get<double>(),
            j.at("gains").at("tracker.steer_gain_1ps").get<double>());
  EXPECT_EQ(moves.back().at("objective_after_m").get<double>(),
            j.at("objective_m").get<double>());
  EXPECT_LT(j.at("objective_m").get<double>(), j.at("initial_objective_m").get<double>());
  // The scenario the search started from, resolved.
  EXPECT_EQ(j.at("scenario").at("seed"), 4);
  EXPECT_EQ(j.at("scenario").at("plant"), "kinematic");
  EXPECT_EQ(j.at("scenario").at("tracker").at("steer_gain_1ps").get<double>(), 1.25);
}

TEST(Cli, ScenarioFileErrorNamesFileLineAndKey) {
  const fs::path dir = tempDir("ft_cli_yaml");
  fs::create_directories(dir);
  const fs::path file = dir / "bad.yaml";
  std::ofstream(file) << "plant: kinematic\nnmpc:\n  horizon: 15\n  weight_x: abc\n";
  const Result r = fieldtrack("run " + file.string() + " --out " + (dir / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(file.string() + ":4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nmpc.weight_x"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, MissingScenarioFileIsAnError) {
  const Result r = fieldtrack("run /nonexistent/s.yaml --out /tmp/never");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/s.yaml"), std::string::npos) << r.output;
}

TEST(Cli, RunWritesTheContractedRunDirectory) {
  const fs::path out = tempDir("ft_cli_run");
  const Result r = fieldtrack("run --set duration_s=20 --seed 3 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"summary.json", "samples.csv", "scenario.yaml", "timing.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(j["seed"], 3);
  for (const char* k :
       {"schema_version", "fieldtrack_version", "scenario", "duration_s", "realtime_factor",
        "tracking", "estimation", "truth", "constraints", "timing_us"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"time_error_true_m", "time_error_est_m", "cross_track_true_m"})
    for (const char* s : {"all", "strips", "headlands"})
      for (const char* q : {"mean", "rms", "p95", "max"})
        EXPECT_TRUE(j["tracking"][k][s].contains(q)) << k << "." << s << "." << q;
  EXPECT_TRUE(j["timing_us"].contains("nmpc_feedback"));
  std::ifstream csv(out / "samples.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* c :
       {"t_s", "segment", "ref_x_m", "ref_y_m", "true_x_m", "true_y_m", "est_x_m", "est_y_m",
        "true_heading_rad", "est_heading_rad", "true_kappa", "est_kappa", "true_mu", "est_mu",
        "cmd_u1_mps", "cmd_u2_radps", "gps_valid", "qp_status"})
    EXPECT_NE(header.find(c), std::string::npos) << c;
}

TEST(Cli, KeysListsEveryKeyWithItsUnit) {
  const Result r = fieldtrack("keys");
  EXPECT_EQ(r.exit_code, 0);
  // Every registered key has a line of its own that starts with its name and shows its unit.
  std::map<std::string, std::string> lines;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    const std::string name = line.substr(0, line.find(' '));
    if (!name.empty()) lines[name] = line;
  }
  for (const ft::KeySpec& k : ft::scenarioKeys()) {
    const auto it = lines.find(k.name);
    ASSERT_NE(it, lines.end()) << k.name << " is not listed";
    const std::string unit = k.unit.empty() ? "-" : k.unit;
    EXPECT_NE(it->second.find(" " + unit + " "), std::string::npos)
        << k.name << ": unit '" << unit << "' missing from: " << it->second;
  }
}

TEST(Cli, BenchJsonHasTheNmpcPhases) {
  const Result r = fieldtrack("bench --json --samples 200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* p : {"nmpc_preparation", "nmpc_feedback"})
    for (const char* q : {"mean", "p50", "p99", "max"})
      EXPECT_TRUE(j["timing_us"][p].contains(q)) << p << "." << q;
}

TEST(Cli, BenchJsonHasTheWholeStepAndOrderedQuantiles) {
  const Result r = fieldtrack("bench --json --samples 200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const auto& t = j["timing_us"];
  ASSERT_TRUE(t.contains("whole_step")) << t.dump();
  for (const auto& [phase, s] : t.items()) {
    for (const char* q : {"p50", "p99", "max"}) ASSERT_TRUE(s.contains(q)) << phase << "." << q;
    EXPECT_LE(s["p50"].get<double>(), s["p99"].get<double>()) << phase;
    EXPECT_LE(s["p99"].get<double>(), s["max"].get<double>()) << phase;
  }
  // The whole step is the sum of the four phases of each sample: its mean is the sum of theirs,
  // and each of its order statistics is at least that of any one phase.
  double sum_of_means = 0;
  for (const char* p : {"mhe_preparation", "mhe_estimation", "nmpc_preparation", "nmpc_feedback"})
    sum_of_means += t[p]["mean"].get<double>();
  EXPECT_NEAR(t["whole_step"]["mean"].get<double>(), sum_of_means, 1e-9 * sum_of_means);
  for (const char* q : {"p50", "p99", "max"})
    EXPECT_GE(t["whole_step"][q].get<double>(), t["combined_feedback"][q].get<double>()) << q;
  const auto& g = j["combined_feedback_by_gps_us"];
  EXPECT_EQ(g["valid_samples"].get<std::size_t>() + g["invalid_samples"].get<std::size_t>(),
            j["samples"].get<std::size_t>());
}

TEST(Cli, BenchPairOfTheSameBinaryRunsBothSidesAlternately) {
  const Result r = fieldtrack(std::string("bench --json --samples 100 --rounds 3 --pair ") +
                              FIELDTRACK_EXE);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["rounds"].get<int>(), 3);
  ASSERT_EQ(j["per_round"].size(), 3u);
  const char* orders[] = {"ab", "ba", "ab"};
  for (int k = 0; k < 3; ++k) {
    const auto& round = j["per_round"][k];
    EXPECT_EQ(round["order"].get<std::string>(), orders[k]);
    EXPECT_GE(round["a_samples"].get<int>(), 100) << k;
    EXPECT_EQ(round["a_samples"].get<int>(), round["b_samples"].get<int>()) << k;
  }
  for (const char* p : {"mhe_preparation", "mhe_estimation", "nmpc_preparation", "nmpc_feedback",
                        "combined_feedback", "whole_step"}) {
    ASSERT_TRUE(j["ratio_a_over_b_median"].contains(p)) << p;
    for (const char* q : {"mean", "p50", "p99", "max"}) {
      const double ratio = j["ratio_a_over_b_median"][p][q]["ratio"].get<double>();
      EXPECT_TRUE(std::isfinite(ratio) && ratio > 0) << p << "." << q << " = " << ratio;
    }
  }
}

TEST(Cli, BenchRoundsWithoutPairIsAnError) {
  const Result r = fieldtrack("bench --rounds 3");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--pair"), std::string::npos) << r.output;
}

TEST(Cli, BenchPairWithAMissingBinaryIsAnError) {
  const Result r = fieldtrack("bench --pair /nonexistent/fieldtrack");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/nonexistent/fieldtrack"), std::string::npos) << r.output;
}

}  // namespace
