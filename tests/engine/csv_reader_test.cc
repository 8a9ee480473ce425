// The CSV reader: lines, line numbers and fields as the callers' error messages need them, and
// numbers in every spelling printf writes.
#include "engine/csv_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace ft {
namespace {

using Fields = std::vector<std::string>;

TEST(ParseCsv, SplitsHeaderAndRowsKeepingLineNumbers) {
  const CsvLines c = parseCsv("x,y,t\n0,0,0\n\n  \t\n1, 2 ,3\n", "path.csv");
  ASSERT_TRUE(c.has_header);
  EXPECT_EQ(c.lines, 5u);
  EXPECT_EQ(c.header.line, 1u);
  EXPECT_EQ(c.header.fields, (Fields{"x", "y", "t"}));
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].line, 2u);
  EXPECT_EQ(c.rows[1].line, 5u);
  EXPECT_EQ(c.rows[1].fields, (Fields{"1", "2", "3"}));
}

TEST(ParseCsv, DropsWindowsLineEndsAndKeepsEmptyFields) {
  const CsvLines c = parseCsv("a,b\r\n1,\r\n,2", "w.csv");
  EXPECT_EQ(c.header.fields, (Fields{"a", "b"}));
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].fields, (Fields{"1", ""}));
  EXPECT_EQ(c.rows[1].fields, (Fields{"", "2"}));
  EXPECT_EQ(c.lines, 3u);
}

TEST(ParseCsv, AFileOfBlankLinesHasNoHeader) {
  const CsvLines c = parseCsv("\n \n", "blank.csv");
  EXPECT_FALSE(c.has_header);
  EXPECT_TRUE(c.rows.empty());
  EXPECT_EQ(c.lines, 2u);
  EXPECT_FALSE(parseCsv("", "empty.csv").has_header);
}

TEST(CsvLines, WhereNamesFileLineAndColumn) {
  const CsvLines c = parseCsv("a\n", "run/samples.csv");
  EXPECT_EQ(c.where(3), "run/samples.csv:3: ");
  EXPECT_EQ(c.where(3, 2), "run/samples.csv:3:2: ");
}

TEST(ReadCsvFile, AMissingFileIsAnErrorNamingIt) {
  const std::string path = ::testing::TempDir() + "csv_reader_test_no_such_file.csv";
  try {
    readCsvFile(path);
    ADD_FAILURE() << "expected a CsvError";
  } catch (const CsvError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot open the file: ", 0), 0u) << e.what();
  }
}

TEST(ParseCsvNumber, ReadsEveryPrintfSpellingAndOutOfRangeMagnitudes) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::pair<const char*, double> cases[] = {{"1.5", 1.5},
                                                  {"-2e-3", -2e-3},
                                                  {"+4", 4.0},
                                                  {" 7\t", 7.0},
                                                  {"inf", inf},
                                                  {"-inf", -inf},
                                                  {"1e999", inf},
                                                  {"-1e999", -inf},
                                                  {"1e-999", 0.0},
                                                  {"-1E-999", -0.0},
                                                  {"0.00001e-320", 0.0},
                                                  {"123456e+400", inf},
                                                  {"1e-99999999999999999999999", 0.0},
                                                  {"1e+99999999999999999999999", inf},
                                                  // Exponents at a long's limits, to which the
                                                  // digit count is added without overflow.
                                                  {"-1.5e9223372036854775807", -inf},
                                                  {"12.5e+9223372036854775807", inf},
                                                  {"0.001e-9223372036854775807", 0.0},
                                                  {"1e-9223372036854775808", 0.0}};
  for (const auto& [text, expected] : cases) {
    double v = 0.0;
    EXPECT_TRUE(parseCsvNumber(text, v)) << text;
    EXPECT_EQ(v, expected) << text;
    EXPECT_EQ(std::signbit(v), std::signbit(expected)) << text;
  }
  for (const char* text : {"nan", "-nan"}) {
    double v = 0.0;
    EXPECT_TRUE(parseCsvNumber(text, v)) << text;
    EXPECT_TRUE(std::isnan(v)) << text;
  }
}

TEST(ParseCsvNumber, RejectsWhatIsNotANumber) {
  for (const char* text : {"", " ", "abc", "2.5x", "1,5", "+-1", "++1", "x_m"}) {
    double v = 0.0;
    EXPECT_FALSE(parseCsvNumber(text, v)) << "'" << text << "'";
  }
}

}  // namespace
}  // namespace ft
