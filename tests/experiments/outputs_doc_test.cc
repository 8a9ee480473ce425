// docs/outputs.md publishes the schema of samples.csv and of the measurement log; the writers'
// column tables (experiments/run_directory.h, engine/measurement_log.h) are the code's. They must
// name the same columns in the same order, with the same units.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "engine/measurement_log.h"
#include "experiments/run_directory.h"

namespace ft {
namespace {

struct DocColumn {
  std::string name, unit;
  bool closed_loop_only = false;  ///< marked † (nan in a replay)
};

/// The rows of the samples.csv table: "| 3–4 | `ref_x_m`, `ref_y_m` | m | ... |" gives two.
std::vector<DocColumn> documentedColumns() {
  std::ifstream in(std::string(FIELDTRACK_SOURCE_DIR) + "/docs/outputs.md");
  std::vector<DocColumn> out;
  bool in_section = false;
  const std::regex row(R"(^\| [0-9–-]+ \| (.*?) \| (.*?) \| .*\|$)");
  const std::regex name("`([a-z0-9_]+)`");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("### ", 0) == 0) in_section = line == "### samples.csv";
    std::smatch m;
    if (!in_section || !std::regex_match(line, m, row)) continue;
    const std::string names = m[1], unit = m[2];
    for (auto it = std::sregex_iterator(names.begin(), names.end(), name);
         it != std::sregex_iterator(); ++it) {
      out.push_back({(*it)[1], unit, line.find("\u2020 |") != std::string::npos});
    }
  }
  return out;
}

TEST(OutputsDoc, SamplesCsvColumnsAreDocumentedInOrderWithTheirUnits) {
  const std::vector<DocColumn> doc = documentedColumns();
  const std::vector<SampleColumn>& code = sampleColumns();
  ASSERT_EQ(doc.size(), code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    EXPECT_EQ(doc[i].name, code[i].name) << "column " << i + 1;
    const std::string unit = code[i].unit;
    if (unit.empty()) {  // dimensionless, a count, a label or a flag
      EXPECT_TRUE(doc[i].unit == "–" || doc[i].unit == "0/1")
          << code[i].name << ": " << doc[i].unit;
    } else {
      EXPECT_EQ(doc[i].unit, unit) << code[i].name;
    }
    EXPECT_EQ(doc[i].closed_loop_only, code[i].closed_loop_only)
        << code[i].name << ": marked \u2020 in the doc iff a replay writes nan there";
  }
}

struct DocLogColumn {
  std::string name, unit, need;
};

/// The rows of the measurement-log table: "| `t_s` | s | required | ... |".
std::vector<DocLogColumn> documentedLogColumns() {
  std::ifstream in(std::string(FIELDTRACK_SOURCE_DIR) + "/docs/outputs.md");
  std::vector<DocLogColumn> out;
  bool in_section = false;
  const std::regex row(R"(^\| `([a-z0-9_]+)` \| (.*?) \| (required|optional) \| .*\|$)");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("### ", 0) == 0) in_section = line.rfind("### measurements.csv", 0) == 0;
    std::smatch m;
    if (in_section && std::regex_match(line, m, row)) out.push_back({m[1], m[2], m[3]});
  }
  return out;
}

TEST(OutputsDoc, MeasurementLogColumnsAreDocumentedInOrderWithUnitsAndNeed) {
  const std::vector<DocLogColumn> doc = documentedLogColumns();
  const std::vector<LogColumn>& code = measurementLogColumns();
  ASSERT_EQ(doc.size(), code.size());
  for (std::size_t i = 0; i < code.size(); ++i) {
    EXPECT_EQ(doc[i].name, code[i].name) << "column " << i + 1;
    const std::string unit = code[i].unit;
    EXPECT_EQ(doc[i].unit, unit.empty() ? "0/1" : unit) << code[i].name;
    EXPECT_EQ(doc[i].need, code[i].need == LogColumn::Need::kRequired ? "required" : "optional")
        << code[i].name;
  }
}

}  // namespace
}  // namespace ft
