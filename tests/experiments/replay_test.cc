// Replay (experiments/replay.h): the replay of a run's measurements.csv with its scenario.yaml is
// the estimator the loop ran — every estimate and every health figure equal bit for bit — for the
// MHE and the EKF on the Bullet paper scenario (with its GPS dropouts), on the paper's stack and
// on fieldtrack's (terrain compensation reading the logged IMU), and on the kinematic plant
// (with a dropout); gaps are filled as documented; a log off the grid, a gap too long and an
// estimator that needs the truth are refused; the command line writes nothing for a bad log.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "batch_test_support.h"
#include "engine/file_io.h"
#include "engine/measurement_log.h"
#include "experiments/replay.h"
#include "experiments/run_directory.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / name;
  fs::remove_all(d);
  return d;
}

struct Case {
  const char* preset;
  const char* estimator;
  const char* extra;  ///< more --set arguments, separated by spaces
  const char* stack = "paper";
};

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return std::string(info.param.preset) + "_" + info.param.estimator + "_" + info.param.stack;
}

class ReplayOfARun : public ::testing::TestWithParam<Case> {};

// The run directory is written and read back as files: the replay sees only measurements.csv and
// scenario.yaml, as a user's would.
TEST_P(ReplayOfARun, GivesTheLoopsEstimatesBitForBit) {
  const Case& c = GetParam();
  Scenario sc = Scenario::fromPreset(c.preset);
  sc.set(std::string("stack=") + c.stack);
  sc.set(std::string("estimator=") + c.estimator);
  sc.set("duration_s=60");
  std::istringstream extra(c.extra);
  for (std::string set; extra >> set;) sc.set(set);
  const RunResult run = runScenario(sc);
  const fs::path dir =
      tempDir(std::string("ft_replay_") + c.preset + "_" + c.estimator + "_" + c.stack);
  writeRunDirectory(dir.string(), sc, run, RunDirectoryOptions{true});

  Scenario again = Scenario::defaults();
  again.mergeYamlFile((dir / "scenario.yaml").string());
  const MeasurementLog log = readMeasurementLog((dir / "measurements.csv").string());
  const ReplayResult r = replayLog(log, again);
  // The Bullet tractor's IMU is in the log, and on the fieldtrack stack the estimator reads it.
  const bool bullet = sc.getString("plant") == "bullet";
  EXPECT_EQ(log.has_imu, bullet);
  EXPECT_EQ(again.getBool("terrain_compensation.enabled"), std::string(c.stack) == "fieldtrack");

  const auto& a = run.recorder.samples();
  const auto& b = r.run.recorder.samples();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(r.filled_samples, 0);
  int invalid = 0, mismatches = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    invalid += a[k].y.gps_valid ? 0 : 1;
    bool same = sameBits(a[k].t_s, b[k].t_s) && a[k].estimate.valid == b[k].estimate.valid &&
                sameBits(a[k].estimate.u1_hat_mps, b[k].estimate.u1_hat_mps) &&
                a[k].estimator.qp_status == b[k].estimator.qp_status &&
                a[k].estimator.qp_iterations == b[k].estimator.qp_iterations &&
                sameBits(a[k].estimator.chi2, b[k].estimator.chi2) &&
                a[k].estimator.param_out_of_bounds == b[k].estimator.param_out_of_bounds &&
                a[k].estimator.rejected_readings == b[k].estimator.rejected_readings;
    for (int i = 0; i < kNx; ++i) same = same && sameBits(a[k].estimate.x(i), b[k].estimate.x(i));
    for (int i = 0; i < kNp; ++i) {
      same = same && sameBits(a[k].estimate.p(i), b[k].estimate.p(i)) &&
             sameBits(a[k].estimator.p_raw(i), b[k].estimator.p_raw(i));
    }
    if (!same && ++mismatches <= 3) {
      ADD_FAILURE() << "sample " << k << " (t " << a[k].t_s << "): loop x " << a[k].estimate.x(0)
                    << " p " << a[k].estimate.p.transpose() << ", replay x " << b[k].estimate.x(0)
                    << " p " << b[k].estimate.p.transpose();
    }
  }
  EXPECT_EQ(mismatches, 0);
  // The property covers GPS dropouts only if the run had some.
  EXPECT_GT(invalid, 0) << "the run had no invalid fix";
  EXPECT_EQ(r.invalid_fixes, invalid);
}

INSTANTIATE_TEST_SUITE_P(
    PresetsAndEstimators, ReplayOfARun,
    ::testing::Values(Case{"paper", "mhe", ""}, Case{"paper", "ekf", ""},
                      Case{"paper", "mhe", "", "fieldtrack"},
                      Case{"paper", "ekf", "", "fieldtrack"},
                      Case{"kinematic", "mhe",
                           "sensors.gps.dropout_start_s=30 sensors.gps.dropout_duration_s=4"},
                      Case{"kinematic", "ekf",
                           "sensors.gps.dropout_start_s=30 sensors.gps.dropout_duration_s=4"}),
    caseName);

/// A short kinematic run's log as text, and its scenario.
struct SmallLog {
  Scenario sc = Scenario::fromPreset("kinematic");
  RunResult run;
  std::string text;
  SmallLog() {
    sc.set("duration_s=20");
    run = runScenario(sc);
    text = measurementsCsv(run.recorder);
  }
  /// The text without data rows first..last (1-based, header excluded).
  std::string without(std::size_t first, std::size_t last) const {
    std::istringstream in(text);
    std::string out, line;
    for (std::size_t k = 0; std::getline(in, line); ++k) {
      if (k < first || k > last) out += line + "\n";
    }
    return out;
  }
};

TEST(Replay, GapIsFilledWithInvalidFixesHoldingTheLastReadings) {
  const SmallLog s;
  const MeasurementLog log = parseMeasurementLog(s.without(41, 43), "log.csv");
  const ReplayResult r = replayLog(log, s.sc);
  const auto& out = r.run.recorder.samples();
  ASSERT_EQ(out.size(), s.run.recorder.samples().size());
  EXPECT_EQ(r.filled_samples, 3);
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].after_line, 41u);
  EXPECT_EQ(r.gaps[0].samples, 3);
  for (std::size_t k = 40; k <= 42; ++k) {
    EXPECT_FALSE(out[k].y.gps_valid) << k;
    EXPECT_DOUBLE_EQ(out[k].t_s, 0.2 * static_cast<double>(k)) << k;
    EXPECT_EQ(out[k].y.delta_rad, out[39].y.delta_rad) << k;
    EXPECT_EQ(out[k].y.u1_mps, out[39].y.u1_mps) << k;
    EXPECT_EQ(out[k].command.u2_radps, out[39].command.u2_radps) << k;
  }
  EXPECT_TRUE(out.back().estimate.x.allFinite());
}

TEST(Replay, GapLongerThanTheLimitIsRefusedNamingTheLine) {
  const SmallLog s;
  const MeasurementLog log = parseMeasurementLog(s.without(41, 46), "log.csv");
  try {
    replayLog(log, s.sc, ReplayOptions{1.0});
    ADD_FAILURE() << "a 1.2 s gap was filled with --max-gap 1";
  } catch (const ReplayError& e) {
    // Line 42 of the text given is the first row after the gap.
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("log.csv:42: t_s 9.2", 0), 0u) << what;
    EXPECT_NE(what.find("follows a gap of 6 missing samples"), std::string::npos) << what;
    EXPECT_NE(what.find("after line 41, longer than --max-gap 1 s"), std::string::npos) << what;
  }
  EXPECT_EQ(replayLog(log, s.sc, ReplayOptions{1.2}).filled_samples, 6);
}

TEST(Replay, RowOffTheSampleGridIsRefusedNamingTheLine) {
  const std::string log_text =
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n"
      "0,0,0,1,0,1,0\n0.2,0.2,0,1,0,1,0\n0.45,0.4,0,1,0,1,0\n";
  const MeasurementLog log = parseMeasurementLog(log_text, "log.csv");
  try {
    replayLog(log, Scenario::fromPreset("kinematic"));
    ADD_FAILURE() << "an irregular row was accepted";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("log.csv:4: t_s 0.45 is"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("off the estimator's sample grid"), std::string::npos)
        << e.what();
  }
  // Within the tolerance, a logger's jitter is accepted, the time stamp kept as logged.
  const MeasurementLog jitter = parseMeasurementLog(
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n"
      "0,0,0,1,0,1,0\n0.205,0.2,0,1,0,1,0\n0.398,0.4,0,1,0,1,0\n",
      "log.csv");
  const ReplayResult r = replayLog(jitter, Scenario::fromPreset("kinematic"));
  ASSERT_EQ(r.run.recorder.samples().size(), 3u);
  EXPECT_EQ(r.run.recorder.samples()[1].t_s, 0.205);
}

TEST(Replay, TwoRowsInOneSamplePeriodAreRefused) {
  const MeasurementLog log = parseMeasurementLog(
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n"
      "0,0,0,1,0,1,0\n0.2,0.2,0,1,0,1,0\n0.205,0.4,0,1,0,1,0\n",
      "log.csv");
  try {
    replayLog(log, Scenario::fromPreset("kinematic"));
    ADD_FAILURE() << "two rows in one slot were accepted";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("log.csv:4: t_s 0.205 falls in the same sample slot"),
              std::string::npos)
        << e.what();
  }
}

TEST(Replay, EstimatorThatReadsTheTruthIsRefused) {
  const SmallLog s;
  Scenario sc = s.sc;
  sc.set("estimator=truth");
  try {
    replayLog(parseMeasurementLog(s.text, "log.csv"), sc);
    ADD_FAILURE() << "the truth estimator was replayed";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("estimator 'truth' reads the plant's ground truth"),
              std::string::npos)
        << e.what();
  }
}

// ---- The command line --------------------------------------------------------------------------

using testing::CommandResult;
using testing::fieldtrack;

/// The named columns of a CSV text, row by row, as text.
std::vector<std::string> columns(const std::string& csv, const std::vector<std::string>& names) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  std::vector<std::size_t> at;
  for (const std::string& n : names) {
    at.push_back(std::find(header.begin(), header.end(), n) - header.begin());
    EXPECT_LT(at.back(), header.size()) << n;
  }
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::istringstream r(line); std::getline(r, line, ',');) f.push_back(line);
    std::string row;
    for (std::size_t i : at) row += (i < f.size() ? f[i] : "?") + ",";
    rows.push_back(row);
  }
  return rows;
}

TEST(ReplayCli, ReplayDirectoryHasTheRunsEstimateColumnsAndRendersItsFigures) {
  const fs::path dir = tempDir("ft_replay_cli");
  const std::string run = (dir / "run").string(), rep = (dir / "replay").string();
  CommandResult r =
      fieldtrack("run --preset paper --seed 2 --set duration_s=40 --log-measurements --out " + run);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = fieldtrack("replay " + run + "/measurements.csv " + run + "/scenario.yaml --out " + rep);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> estimated = {"t_s",
                                              "segment",
                                              "ref_x_m",
                                              "ref_y_m",
                                              "est_x_m",
                                              "est_y_m",
                                              "est_heading_rad",
                                              "est_delta_rad",
                                              "est_kappa",
                                              "est_mu",
                                              "cmd_u1_mps",
                                              "cmd_u2_radps",
                                              "meas_gps_x_m",
                                              "meas_gps_y_m",
                                              "gps_valid",
                                              "meas_delta_rad",
                                              "meas_u1_mps",
                                              "meas_u2_radps",
                                              "time_error_est_m",
                                              "est_qp_status",
                                              "est_qp_iterations",
                                              "est_chi2"};
  const std::string a = readFileText(run + "/samples.csv"), b = readFileText(rep + "/samples.csv");
  EXPECT_EQ(a.substr(0, a.find('\n')), b.substr(0, b.find('\n'))) << "same schema";
  EXPECT_EQ(columns(a, estimated), columns(b, estimated));
  for (const std::string& row : columns(b, {"true_x_m", "true_kappa", "qp_status", "fallback"})) {
    ASSERT_EQ(row, "nan,nan,nan,nan,");
  }
  const nlohmann::ordered_json summary = readJsonFile(rep + "/summary.json");
  EXPECT_EQ(summary["replay"]["log"], run + "/measurements.csv");
  EXPECT_EQ(summary["replay"]["scenario_file"], run + "/scenario.yaml");
  EXPECT_TRUE(summary["controller"].is_null());
  EXPECT_TRUE(fs::exists(rep + "/scenario.yaml"));
  r = fieldtrack("figures " + rep);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"fig5_paths.png", "fig6_inputs.png", "fig7_estimates.png", "fig8_error.png", "table1.md"}) {
    EXPECT_TRUE(fs::exists(rep + "/figures/" + f)) << f;
  }
}

/// A log of `rows` data rows (kinematic time grid), then `tail` verbatim.
std::string logText(int rows, const std::string& tail = "") {
  std::string s = "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n";
  for (int k = 0; k < rows; ++k) {
    s += std::to_string(0.2 * k) + "," + std::to_string(0.3 * k) + ",0,1,0,1.5,0\n";
  }
  return s + tail;
}

TEST(ReplayCli, MalformedLogIsAnInputErrorAndNothingIsWritten) {
  const fs::path dir = tempDir("ft_replay_bad");
  fs::create_directories(dir);
  struct Bad {
    const char* name;
    std::string text;
    std::string message;
  };
  const std::vector<Bad> bad = {
      {"missing_column", "t_s,gps_x_m,gps_y_m,gps_valid,u1_mps,u2_radps\n0,0,0,1,0,0\n",
       ":1: missing column 'delta_rad'"},
      {"text", logText(3, "0.6,x1,0,1,0,1.5,0\n"), ":5:2: column 'gps_x_m': expected a finite"},
      {"nan", logText(3, "0.6,0,0,1,nan,1.5,0\n"), ":5:5: column 'delta_rad'"},
      {"inf", logText(3, "0.6,0,0,1,0,inf,0\n"), ":5:6: column 'u1_mps'"},
      {"truncated", logText(3, "0.6,0,0,1,0,1."), ":5: truncated last line"},
      {"backwards", logText(3, "0.2,0,0,1,0,1.5,0\n"), ":5:1: time goes backwards"},
      {"duplicate", logText(3, "0.4,0,0,1,0,1.5,0\n"), ":5:1: duplicate time stamp"},
      {"off_grid", logText(3, "0.5,0,0,1,0,1.5,0\n"), ":5: t_s 0.5 is"},
  };
  for (const Bad& b : bad) {
    const fs::path log = dir / (std::string(b.name) + ".csv");
    std::ofstream(log) << b.text;
    const fs::path out = dir / (std::string(b.name) + "_out");
    const CommandResult r =
        fieldtrack("replay " + log.string() + " --preset kinematic --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << b.name << ": " << r.output;
    EXPECT_NE(r.output.find(log.string() + b.message), std::string::npos)
        << b.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << b.name;
  }
}

TEST(ReplayCli, LogOverOneGibibyteIsRefusedBeforeReading) {
  const fs::path dir = tempDir("ft_replay_big");
  fs::create_directories(dir);
  const fs::path log = dir / "big.csv";
  std::ofstream(log) << logText(3);
  fs::resize_file(log, kMaxMeasurementLogBytes + 1);  // sparse: no disk, no time
  const CommandResult r = fieldtrack("replay " + log.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(log.string() + ": 1073741825 bytes, more than a measurement log may "
                                         "have (1073741824 bytes)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove(log);
}

TEST(ReplayCli, ReplayIntoAnExistingRunDirectoryLeavesItIntactOnError) {
  const fs::path dir = tempDir("ft_replay_keep");
  const std::string run = (dir / "run").string();
  ASSERT_EQ(fieldtrack("run --preset kinematic --set duration_s=5 --out " + run).exit_code, 0);
  const std::string before = readFileText(run + "/samples.csv");
  std::ofstream(dir / "bad.csv") << logText(3, "0.6,0,0,1,0,1.5");
  const CommandResult r = fieldtrack("replay " + (dir / "bad.csv").string() + " --out " + run);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(readFileText(run + "/samples.csv"), before);
  EXPECT_TRUE(fs::exists(run + "/summary.json"));
}

}  // namespace
}  // namespace ft
