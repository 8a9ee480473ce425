// samples.csv's tilt columns: the chassis roll and pitch that the Bullet tractor reports, against
// the tilt of a plane field under it; zero on the kinematic plant, which has no chassis.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/run.h"
#include "experiments/run_directory.h"

namespace ft {
namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t c = 0; c < header.size(); ++c)
      if (header[c] == name) return static_cast<int>(c);
    ADD_FAILURE() << "samples.csv has no column " << name;
    return 0;
  }
};

Table parse(const std::string& csv) {
  Table t;
  std::istringstream in(csv);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::istringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    if (first) {
      t.header = fields;
      first = false;
    } else {
      t.rows.push_back(fields);
    }
  }
  return t;
}

Scenario tilted(const std::string& plant) {
  Scenario sc = Scenario::defaults();
  sc.set("plant", plant, "test");
  sc.set("estimator", "truth", "test");
  sc.set("duration_s", "12", "test");
  sc.set("terrain.bump_rms_m", "0", "test");
  sc.set("terrain.slope", "0.06", "test");
  sc.set("terrain.side_slope", "0.08", "test");
  return sc;
}

TEST(SamplesCsv, TheChassisRollAndPitchAreTheTiltOfTheFieldUnderTheHeading) {
  constexpr double kSlopeX = 0.06, kSlopeY = 0.08;
  const Table t = parse(samplesCsv(runScenario(tilted("bullet"))));
  const int ct = t.column("t_s"), ch = t.column("true_heading_rad");
  const int cr = t.column("true_roll_rad"), cp = t.column("true_pitch_rad");
  int checked = 0;
  double max_roll = 0.0;
  for (const auto& row : t.rows) {
    if (std::stod(row[ct]) < 2.0) continue;  // the tractor settles on its tires
    const double psi = std::stod(row[ch]);
    // The field's rise per metre ahead of the tractor and to its left.
    const double ahead = std::cos(psi) * kSlopeX + std::sin(psi) * kSlopeY;
    const double left = -std::sin(psi) * kSlopeX + std::cos(psi) * kSlopeY;
    const double roll = std::stod(row[cr]), pitch = std::stod(row[cp]);
    // Within 0.6 degrees: the tires' deflection under the load that the slope moves across them.
    EXPECT_NEAR(roll, std::atan(left), 0.01) << "t = " << row[ct] << " s";
    EXPECT_NEAR(pitch, std::atan(ahead), 0.01) << "t = " << row[ct] << " s";
    max_roll = std::max(max_roll, std::abs(roll));
    ++checked;
  }
  EXPECT_GT(checked, 40);
  EXPECT_GT(max_roll, 0.05);  // the run's headings put the slope across the tractor
}

TEST(SamplesCsv, TheKinematicPlantHasNoTilt) {
  const Table t = parse(samplesCsv(runScenario(tilted("kinematic"))));
  const int cr = t.column("true_roll_rad"), cp = t.column("true_pitch_rad");
  ASSERT_FALSE(t.rows.empty());
  for (const auto& row : t.rows) {
    EXPECT_EQ(std::stod(row[cr]), 0.0);
    EXPECT_EQ(std::stod(row[cp]), 0.0);
  }
}

}  // namespace
}  // namespace ft
