// docs/outputs.md publishes the schema of samples.csv; the writer's column table
// (experiments/run_directory.h) is the code's. They must name the same columns in the same order,
// with the same units.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "experiments/run_directory.h"

namespace ft {
namespace {

struct DocColumn {
  std::string name, unit;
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
      out.push_back({(*it)[1], unit});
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
  }
}

}  // namespace
}  // namespace ft
