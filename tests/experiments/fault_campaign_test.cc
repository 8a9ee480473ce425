// The fault campaign's CI slice (docs/results.md, "Fault campaign"): `fieldtrack batch --faults
// random` over 50 runs, half on the Bullet tractor, half on the kinematic plant, and the loop's
// contract over them: no crash, no non-finite value in any output, every safe stop explained. A
// faulted run replays bit for bit from its scenario.yaml, and the faults' own random stream leaves
// the run before its first fault as it is without faults. A reference that restarts mid-run
// stops the tractor safely, and the run says why.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch_test_support.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using testing::fieldtrack;
using testing::freshDir;
using testing::readFile;

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readFile(p)); }

/// The rows of a samples.csv with t_s below t.
std::string rowsBefore(const std::string& csv, double t) {
  std::istringstream in(csv);
  std::string line, out;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (std::stod(line.substr(0, line.find(','))) >= t - 1e-9) break;
    out += line + "\n";
  }
  return out;
}

// One test, so that ctest (one process per test) runs the 50-run batch once.
TEST(FaultCampaign, TheLoopsContractHoldsAndFaultedRunsReplay) {
  const fs::path dir = freshDir("ft_fault_campaign") / "b";
  const auto batch = fieldtrack(
      "batch --faults random --runs 25 --jobs 2 --seed 11 --vary "
      "plant+mhe.param_damping=bullet+1e5,kinematic+100 --out " +
      dir.string());
  ASSERT_EQ(batch.exit_code, 0) << batch.output;

  // The contract.
  const auto s = readJson(dir / "batch_summary.json");
  ASSERT_TRUE(s.contains("faults")) << s.dump(2);
  const auto& f = s["faults"];
  std::cout << f.dump(2) << "\n";
  EXPECT_EQ(f["runs"].get<int>(), 50);
  EXPECT_EQ(f["crashed"].get<int>(), 0);
  EXPECT_EQ(f["nonfinite_runs"].get<int>(), 0);
  EXPECT_EQ(f["safe_stops_explained"].get<int>(), f["safe_stops"].get<int>());
  EXPECT_TRUE(f["contract_met"].get<bool>());
  EXPECT_GT(f["safe_stops"].get<int>(), 0) << "the campaign should exercise the safe stops";
  EXPECT_GT(f["recovery"]["measured"].get<int>(), 0);

  // A faulted run replays bit for bit from its scenario.yaml.
  const fs::path run3 = dir / "runs" / "3";
  const fs::path replay = freshDir("ft_fault_replay") / "r";
  const auto r =
      fieldtrack("run " + (run3 / "scenario.yaml").string() + " --out " + replay.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(readFile(run3 / "samples.csv"), readFile(replay / "samples.csv"));

  // The faults' own stream leaves the run before the first fault as it is without faults: runs
  // with nothing from the start (offsets, biases, caps), whose drawn windows begin at 20 s or
  // later.
  int checked = 0;
  for (int k = 0; k < 50 && checked < 3; ++k) {
    const fs::path run = dir / "runs" / std::to_string(k);
    const auto sc = readJson(run / "summary.json")["scenario"];
    if (sc["start"]["lateral_offset_m"].get<double>() != 2.0 ||
        sc["nmpc"]["max_qp_iterations"].get<long>() != 400 ||
        sc["sensors"]["steer_angle"]["bias_rad"].get<double>() != 0.0 ||
        sc["sensors"]["wheel_speed"]["bias_mps"].get<double>() != 0.0)
      continue;
    const fs::path plain = freshDir("ft_fault_plain_" + std::to_string(k)) / "r";
    const std::string plant = sc["plant"].get<std::string>();
    const auto p = fieldtrack("run --seed " + std::to_string(sc["seed"].get<long long>()) +
                              " --set plant=" + plant + " --set mhe.param_damping=" +
                              (plant == "bullet" ? "1e5" : "100") + " --out " + plain.string());
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_EQ(rowsBefore(readFile(run / "samples.csv"), 20.0),
              rowsBefore(readFile(plain / "samples.csv"), 20.0))
        << "run " << k;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(FaultCampaign, AReferenceRestartStopsTheTractorSafelyAndSaysWhy) {
  const fs::path out = freshDir("ft_fault_restart") / "r";
  const auto r = fieldtrack("run --preset kinematic --seed 1 --set reference.restart_s=40 --out " +
                            out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto h = readJson(out / "summary.json")["health"];
  EXPECT_EQ(h["reference_restart"]["t_s"].get<double>(), 40.0);
  // 40 s at 1.5 m/s along the pattern: the reference's point jumps tens of metres.
  EXPECT_GT(h["reference_restart"]["jump_m"].get<double>(), 10.0);
  ASSERT_EQ(h["safe_stops"].size(), 1u) << h.dump(2);
  EXPECT_EQ(h["safe_stops"][0]["reason"], "divergence");
  EXPECT_GE(h["safe_stops"][0]["t_s"].get<double>(), 40.0);
  EXPECT_FALSE(h["safe_stops"][0]["detail"].get<std::string>().empty());
  EXPECT_EQ(h["nonfinite_values"].get<int>(), 0);
  const std::string verdict = h["verdict"].get<std::string>();
  EXPECT_NE(verdict.find("the reference restarted at t = 40.0 s"), std::string::npos) << verdict;
  EXPECT_NE(r.output.find("the reference restarted"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace ft
