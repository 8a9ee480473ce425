// `fieldtrack budget` (experiments/budget.h): which rows apply to which scenario, and a small
// kinematic budget end to end: its rows paired on the same seeds, its floor not above the
// baseline, budget.json and budget.csv written and telling the same numbers; an unknown key is
// refused before any run starts.
#include "experiments/budget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "batch_test_support.h"
#include "experiments/bootstrap.h"

namespace ft {
namespace {

namespace fs = std::filesystem;
using testing::fieldtrack;
using testing::freshDir;
using testing::readFile;

/// A budget of the kinematic plant short enough for CI: one strip and one headland turn after
/// the scoring window opens at 15 s, two seeds.
const std::string kSmallBudget = "budget --preset kinematic --seeds 2 --set duration_s=40 --jobs 2";

const BudgetRow& rowNamed(const std::vector<BudgetRow>& rows, const std::string& name) {
  const auto it =
      std::find_if(rows.begin(), rows.end(), [&](const BudgetRow& r) { return r.name == name; });
  if (it == rows.end()) throw std::runtime_error("no row " + name);
  return *it;
}

TEST(Budget, RowsApplyToTheScenarioAtHand) {
  const std::vector<BudgetRow> paper = budgetRows(Scenario::fromPreset("paper"));
  for (const char* name :
       {"bumps", "gps_noise", "steer_angle_noise", "wheel_speed_noise", "steer_rate_noise",
        "antenna_sway", "gps_faults", "actuator_lag", "wheel_speed_loop", "estimation", "all"}) {
    EXPECT_TRUE(rowNamed(paper, name).applicable)
        << name << ": " << rowNamed(paper, name).not_applicable;
  }
  // The paper field is one soil: no patches to remove.
  EXPECT_FALSE(rowNamed(paper, "slip_variation").applicable);
  // The antenna moves to the rear axle's height: below the roll bar's 2 m, above the ground.
  const BudgetRow& sway = rowNamed(paper, "antenna_sway");
  ASSERT_EQ(sway.settings.size(), 1u);
  EXPECT_EQ(sway.settings[0].first, "sensors.gps.antenna_height_m");
  EXPECT_GT(std::stod(sway.settings[0].second), 0.3);
  EXPECT_LT(std::stod(sway.settings[0].second), 0.45);

  const std::vector<BudgetRow> kin = budgetRows(Scenario::fromPreset("kinematic"));
  for (const char* name : {"bumps", "antenna_sway", "actuator_lag", "wheel_speed_loop",
                           "slip_variation", "gps_faults"}) {
    EXPECT_FALSE(rowNamed(kin, name).applicable) << name;
    EXPECT_FALSE(rowNamed(kin, name).not_applicable.empty()) << name;
    EXPECT_TRUE(rowNamed(kin, name).settings.empty()) << name;
  }
  // The floor holds the settings of every applicable row.
  std::size_t settings = 0;
  for (const BudgetRow& r : kin) {
    if (r.applicable && r.name != "all") settings += r.settings.size();
  }
  EXPECT_EQ(rowNamed(kin, "all").settings.size(), settings);

  Scenario truth = Scenario::fromPreset("kinematic");
  truth.set("estimator=truth");
  const std::vector<BudgetRow> t = budgetRows(truth);
  EXPECT_FALSE(rowNamed(t, "estimation").applicable);
  EXPECT_FALSE(rowNamed(t, "gps_noise").applicable);
  EXPECT_FALSE(rowNamed(t, "all").applicable) << "no source left to remove";
}

// The ideal wheel-speed loop takes the loop's compensation out with the loop's error: on the
// paper's stack, which has none, it sets the ideal loop alone; on the fieldtrack stack (gain 2)
// it sets the gain to 0 as well, and so does the floor.
TEST(Budget, AnIdealWheelSpeedLoopRowTakesTheCompensationOut) {
  const auto settingsOf = [](const BudgetRow& r) {
    return std::map<std::string, std::string>(r.settings.begin(), r.settings.end());
  };
  const BudgetRow paper = rowNamed(budgetRows(Scenario::fromPreset("paper")), "wheel_speed_loop");
  EXPECT_EQ(settingsOf(paper),
            (std::map<std::string, std::string>{{"vehicle.ideal_speed_loop", "true"}}));

  Scenario stack = Scenario::fromPreset("paper");
  stack.set("stack=fieldtrack");
  ASSERT_GT(stack.getDouble("speed_loop.gain"), 0.0);
  const std::vector<BudgetRow> rows = budgetRows(stack);
  for (const char* name : {"wheel_speed_loop", "all"}) {
    const auto s = settingsOf(rowNamed(rows, name));
    EXPECT_EQ(s.count("vehicle.ideal_speed_loop"), 1u) << name;
    ASSERT_EQ(s.count("speed_loop.gain"), 1u) << name;
    EXPECT_EQ(std::stod(s.at("speed_loop.gain")), 0.0) << name;
  }
  // A loop that is already ideal has no error to remove: the row does not apply, rather than
  // measuring the compensation alone under the loop's name.
  stack.set("vehicle.ideal_speed_loop=true");
  const BudgetRow ideal = rowNamed(budgetRows(stack), "wheel_speed_loop");
  EXPECT_FALSE(ideal.applicable);
  EXPECT_TRUE(ideal.settings.empty());
  EXPECT_NE(ideal.not_applicable.find("vehicle.ideal_speed_loop"), std::string::npos)
      << ideal.not_applicable;
}

nlohmann::json readJson(const fs::path& p) { return nlohmann::json::parse(readFile(p)); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

TEST(Budget, SmallKinematicBudgetIsPairedAndConsistent) {
  const fs::path dir = freshDir("ft_budget_small") / "b";
  const auto r = fieldtrack(kSmallBudget + " --out " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not applicable"), std::string::npos) << r.output;
  for (const char* f : {"budget.json", "budget.csv", "budget.png", "budget.svg", "budget.pdf"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const nlohmann::json j = readJson(dir / "budget.json");
  ASSERT_TRUE(j["complete"].get<bool>());
  EXPECT_EQ(j["seeds"].get<int>(), 2);
  EXPECT_EQ(j["scenario"]["plant"].get<std::string>(), "kinematic");
  const auto run_seeds = j["run_seeds"].get<std::vector<long long>>();
  ASSERT_EQ(run_seeds.size(), 2u);

  // Pairing: the k-th run is seed index k / A, alternative k % A; every alternative of one seed
  // index ran on that seed.
  int alternatives = 0;
  for (const auto& row : j["rows"]) alternatives += row["applicable"].get<bool>() ? 1 : 0;
  ASSERT_GE(alternatives, 3);
  for (int k = 0; k < 2 * alternatives; ++k) {
    const nlohmann::json s = readJson(dir / "runs" / std::to_string(k) / "summary.json");
    EXPECT_EQ(s["seed"].get<long long>(), run_seeds[k / alternatives]) << "run " << k;
  }

  std::map<std::string, nlohmann::json> rows;
  for (const auto& row : j["rows"]) rows[row["name"].get<std::string>()] = row;
  ASSERT_TRUE(rows.count("baseline") && rows.count("all"));
  EXPECT_FALSE(rows["bumps"]["applicable"].get<bool>());
  EXPECT_FALSE(rows["bumps"].contains("strips"));
  const nlohmann::json& base = rows["baseline"];
  for (const char* m : {"strips", "headlands"}) {
    const double b = base[m]["median_m"].get<double>();
    ASSERT_GT(b, 0.0);
    // Removing every noise source and estimation does not make the tracking worse.
    EXPECT_LE(rows["all"][m]["median_m"].get<double>(), b) << m;
    for (const auto& [name, row] : rows) {
      if (name == "baseline" || !row["applicable"].get<bool>()) continue;
      ASSERT_EQ(row["runs"]["ok"].get<int>(), 2) << name;
      // The difference is the median of the per-seed pairs, the share its ratio to the baseline.
      std::vector<double> d;
      for (int s = 0; s < 2; ++s) {
        d.push_back(base[m]["per_seed_m"][s].get<double>() - row[m]["per_seed_m"][s].get<double>());
      }
      const double diff = statistic(d, Statistic::kMedian);
      EXPECT_DOUBLE_EQ(row[m]["difference_m"].get<double>(), diff) << name << " " << m;
      EXPECT_DOUBLE_EQ(row[m]["share"].get<double>(), diff / b) << name << " " << m;
      EXPECT_LE(row[m]["difference_ci95_m"][0].get<double>(), diff) << name << " " << m;
      EXPECT_GE(row[m]["difference_ci95_m"][1].get<double>(), diff) << name << " " << m;
    }
  }

  // budget.csv: one line per row of budget.json, the same numbers.
  std::istringstream csv(readFile(dir / "budget.csv"));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = split(line);
  std::size_t lines = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = split(line);
    ASSERT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> c;
    for (std::size_t i = 0; i < cells.size(); ++i) c[header[i]] = cells[i];
    const nlohmann::json& row = j["rows"][lines++];
    EXPECT_EQ(c["row"], row["name"].get<std::string>());
    EXPECT_EQ(c["applicable"], row["applicable"].get<bool>() ? "true" : "false");
    if (!row["applicable"].get<bool>()) {
      EXPECT_EQ(c["strips_median_m"], "") << line;
      continue;
    }
    for (const char* m : {"strips", "headlands"}) {
      EXPECT_EQ(std::stod(c[std::string(m) + "_median_m"]), row[m]["median_m"].get<double>())
          << line;
      if (row["name"] != "baseline") {
        EXPECT_EQ(std::stod(c[std::string(m) + "_difference_m"]),
                  row[m]["difference_m"].get<double>())
            << line;
        EXPECT_EQ(std::stod(c[std::string(m) + "_share"]), row[m]["share"].get<double>()) << line;
      }
    }
  }
  EXPECT_EQ(lines, j["rows"].size());

  // A rerun resumes: nothing left to run, the same budget.
  const std::string before = readFile(dir / "budget.csv");
  const auto again = fieldtrack(kSmallBudget + " --out " + dir.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 to run"), std::string::npos) << again.output;
  EXPECT_EQ(readFile(dir / "budget.csv"), before);
}

TEST(Budget, UnknownSetKeyIsAnErrorBeforeAnyRun) {
  const fs::path dir = freshDir("ft_budget_bad_key") / "b";
  const auto r = fieldtrack(kSmallBudget + " --set sensors.gps.sigma=0.1 --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sensors.gps.sigma"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir)) << "nothing is written";
}

}  // namespace
}  // namespace ft
