// The measurement-log format (engine/measurement_log.h): rows written are read back bit for bit,
// the IMU's columns included, optional and unknown columns are handled as documented, and every
// malformed log is refused naming the file, the line and, for a field, the column.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "engine/measurement_log.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const std::string kHeader = measurementLogHeader(false);

/// The message of the MeasurementLogError that parsing `text` throws ("" if it parses).
std::string errorOf(const std::string& text) {
  try {
    parseMeasurementLog(text, "log.csv");
  } catch (const MeasurementLogError& e) {
    return e.what();
  }
  return "";
}

TEST(MeasurementLog, WrittenRowsReadBackBitForBit) {
  const double awkward[] = {0.1 + 0.2, -0.0, 5e-324, 1.0 / 3.0, -123456.789012345678, 1e300};
  std::string text = kHeader;
  std::vector<std::pair<Measurement, Command>> written;
  for (int k = 0; k < 6; ++k) {
    Measurement y;
    y.t_s = 0.2 * k;
    y.gps_W_m = Eigen::Vector2d(awkward[k], -awkward[(k + 1) % 6]);
    y.gps_valid = k % 2 == 0;
    y.delta_rad = awkward[(k + 2) % 6];
    y.u1_mps = awkward[(k + 3) % 6];
    y.u2_radps = awkward[(k + 4) % 6];
    Command c{awkward[(k + 5) % 6], awkward[k] / 7.0, k == 5};
    written.emplace_back(y, c);
    text += measurementLogRow(y, c, false);
  }
  const MeasurementLog log = parseMeasurementLog(text, "log.csv");
  ASSERT_EQ(log.samples.size(), written.size());
  EXPECT_TRUE(log.has_command);
  EXPECT_TRUE(log.ignored_columns.empty());
  for (std::size_t k = 0; k < written.size(); ++k) {
    const Measurement& a = written[k].first;
    const LogSample& b = log.samples[k];
    EXPECT_EQ(b.line, k + 2);
    EXPECT_TRUE(sameBits(a.t_s, b.y.t_s)) << k;
    EXPECT_TRUE(sameBits(a.gps_W_m.x(), b.y.gps_W_m.x())) << k;
    EXPECT_TRUE(sameBits(a.gps_W_m.y(), b.y.gps_W_m.y())) << k;
    EXPECT_EQ(a.gps_valid, b.y.gps_valid) << k;
    EXPECT_TRUE(sameBits(a.delta_rad, b.y.delta_rad)) << k;
    EXPECT_TRUE(sameBits(a.u1_mps, b.y.u1_mps)) << k;
    EXPECT_TRUE(sameBits(a.u2_radps, b.y.u2_radps)) << k;
    EXPECT_TRUE(sameBits(written[k].second.u1_mps, b.command.u1_mps)) << k;
    EXPECT_TRUE(sameBits(written[k].second.u2_radps, b.command.u2_radps)) << k;
    EXPECT_EQ(written[k].second.brake, b.command.brake) << k;
  }
}

TEST(MeasurementLog, ImuColumnsAreWrittenOnlyWithImuAndReadBackBitForBit) {
  EXPECT_EQ(measurementLogHeader(false).find("imu"), std::string::npos);
  const std::string header = measurementLogHeader(true);
  EXPECT_NE(header.find(",imu_valid,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,"
                        "accel_y_mps2,accel_z_mps2\n"),
            std::string::npos)
      << header;
  const double awkward[] = {0.1 + 0.2, -0.0, 5e-324, 1.0 / 3.0, -123456.789012345678, 1e300};
  std::string text = header;
  std::vector<Measurement> written;
  for (int k = 0; k < 6; ++k) {
    Measurement y;
    y.t_s = 0.2 * k;
    y.imu_valid = k != 3;
    for (int a = 0; a < 3; ++a) {
      y.gyro_B_radps(a) = awkward[(k + a) % 6];
      y.accel_B_mps2(a) = -awkward[(k + a + 3) % 6];
    }
    written.push_back(y);
    text += measurementLogRow(y, Command{}, true);
  }
  const MeasurementLog log = parseMeasurementLog(text, "log.csv");
  EXPECT_TRUE(log.has_imu);
  EXPECT_TRUE(log.ignored_columns.empty());
  ASSERT_EQ(log.samples.size(), written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    const Measurement& a = written[k];
    const Measurement& b = log.samples[k].y;
    EXPECT_EQ(a.imu_valid, b.imu_valid) << k;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(sameBits(a.gyro_B_radps(i), b.gyro_B_radps(i))) << k << " gyro " << i;
      EXPECT_TRUE(sameBits(a.accel_B_mps2(i), b.accel_B_mps2(i))) << k << " accel " << i;
    }
  }
}

TEST(MeasurementLog, WithoutImuColumnsNoSampleHasAnImuReading) {
  const MeasurementLog log = parseMeasurementLog(
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n0,1,2,1,0,0,0\n", "log.csv");
  EXPECT_FALSE(log.has_imu);
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_FALSE(log.samples[0].y.imu_valid);
  EXPECT_EQ(log.samples[0].y.gyro_B_radps, Eigen::Vector3d::Zero());
  EXPECT_EQ(log.samples[0].y.accel_B_mps2, Eigen::Vector3d::Zero());
}

TEST(MeasurementLog, SomeImuColumnsWithoutTheOthersAreRefusedNamingTheFirstMissing) {
  const std::string e = errorOf(
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps,imu_valid,gyro_x_radps,"
      "gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_z_mps2\n0,0,0,1,0,0,0,1,0,0,0,0,9.81\n");
  EXPECT_NE(e.find("log.csv:1: missing column 'accel_y_mps2'"), std::string::npos) << e;
}

TEST(MeasurementLog, AnInvalidImuSampleMayHaveNoValuesAndAValidOneMust) {
  const std::string imu_header =
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps,imu_valid,gyro_x_radps,"
      "gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2\n";
  const MeasurementLog log = parseMeasurementLog(
      imu_header + "0,0,0,1,0,0,0,0,,,,,,\n0.2,0,0,1,0,0,0,0,nan,nan,nan,nan,nan,nan\n", "log.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  for (const LogSample& s : log.samples) {
    EXPECT_FALSE(s.y.imu_valid);
    EXPECT_EQ(s.y.gyro_B_radps, Eigen::Vector3d::Zero());
    EXPECT_EQ(s.y.accel_B_mps2, Eigen::Vector3d::Zero());
  }
  const std::string e = errorOf(imu_header + "0,0,0,1,0,0,0,1,0,nan,0,0,0,9.81\n");
  EXPECT_NE(e.find("log.csv:2:10: column 'gyro_y_radps'"), std::string::npos) << e;
}

TEST(MeasurementLog, ColumnsAreFoundByNameAndUnknownOnesAreReportedNotRead) {
  const MeasurementLog log = parseMeasurementLog(
      "imu_yaw_rate_radps,u2_radps,u1_mps,delta_rad,gps_valid,gps_y_m,gps_x_m,t_s\n"
      "0.5,0.02,1.5,0.1,1,20,10,3\n",
      "log.csv");
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_EQ(log.ignored_columns, std::vector<std::string>{"imu_yaw_rate_radps"});
  const LogSample& s = log.samples[0];
  EXPECT_EQ(s.y.t_s, 3.0);
  EXPECT_EQ(s.y.gps_W_m, Eigen::Vector2d(10.0, 20.0));
  EXPECT_EQ(s.y.u1_mps, 1.5);
  // No command logged: the command reads as the measured input.
  EXPECT_FALSE(log.has_command);
  EXPECT_EQ(s.command.u1_mps, 1.5);
  EXPECT_EQ(s.command.u2_radps, 0.02);
  EXPECT_FALSE(s.command.brake);
}

TEST(MeasurementLog, AnInvalidFixMayHaveNoPosition) {
  const MeasurementLog log = parseMeasurementLog(
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n"
      "0,,,0,0,0,0\n"
      "0.2,nan,nan,0,0,0,0\n",
      "log.csv");
  ASSERT_EQ(log.samples.size(), 2u);
  for (const LogSample& s : log.samples) {
    EXPECT_FALSE(s.y.gps_valid);
    EXPECT_TRUE(s.y.gps_W_m.allFinite());
  }
  EXPECT_NE(errorOf("t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n"
                    "0,inf,0,0,0,0,0\n"),
            "");
}

const std::string kMinimalHeader = "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps\n";

TEST(MeasurementLog, MissingColumnIsNamedWithItsUnit) {
  const std::string e = errorOf("t_s,gps_x_m,gps_y_m,gps_valid,u1_mps,u2_radps\n0,0,0,1,0,0\n");
  EXPECT_NE(e.find("log.csv:1: missing column 'delta_rad' [rad]"), std::string::npos) << e;
}

TEST(MeasurementLog, OneCommandColumnWithoutTheOtherIsRefused) {
  const std::string e = errorOf(
      "t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps,"
      "cmd_u1_mps\n0,0,0,1,0,0,0,0\n");
  EXPECT_NE(e.find("log.csv:1: missing column 'cmd_u2_radps'"), std::string::npos) << e;
}

TEST(MeasurementLog, ColumnNamedTwiceIsRefused) {
  const std::string e = errorOf("t_s,gps_x_m,gps_y_m,gps_valid,delta_rad,u1_mps,u2_radps,t_s\n");
  EXPECT_NE(e.find("log.csv:1:8: column 't_s' named twice (also column 1)"), std::string::npos)
      << e;
}

TEST(MeasurementLog, TextInANumberNamesLineColumnAndField) {
  const std::string e = errorOf(kMinimalHeader + "0,0,0,1,0,0,0\n0.2,0,0,1,0,fast,0\n");
  EXPECT_NE(e.find("log.csv:3:6: column 'u1_mps': expected a finite number [m/s], found 'fast'"),
            std::string::npos)
      << e;
}

TEST(MeasurementLog, NanAndInfAreRefused) {
  for (const char* bad : {"nan", "inf", "-inf", "1e999"}) {
    const std::string e = errorOf(kMinimalHeader + "0,0,0,1," + bad + ",0,0\n");
    EXPECT_NE(e.find("log.csv:2:5: column 'delta_rad': expected a finite number"),
              std::string::npos)
        << bad << ": " << e;
  }
  const std::string e = errorOf(kMinimalHeader + "0,nan,0,1,0,0,0\n");
  EXPECT_NE(e.find("log.csv:2:2: column 'gps_x_m'"), std::string::npos) << e;
}

TEST(MeasurementLog, FlagOtherThanZeroOrOneIsRefused) {
  const std::string e = errorOf(kMinimalHeader + "0,0,0,4,0,0,0\n");
  EXPECT_NE(e.find("log.csv:2:4: column 'gps_valid': expected 0 or 1, found '4'"),
            std::string::npos)
      << e;
}

TEST(MeasurementLog, RowWithAnotherFieldCountIsRefused) {
  const std::string e = errorOf(kMinimalHeader + "0,0,0,1,0,0,0\n0.2,0,0,1,0\n");
  EXPECT_NE(e.find("log.csv:3: expected 7 fields as the header has, found 5"), std::string::npos)
      << e;
}

TEST(MeasurementLog, TruncatedLastLineIsRefused) {
  // Cut mid-row and mid-number: the missing line end is what gives either away.
  for (const char* tail : {"0.2,0,0,1,0", "0.2,0,0,1,0,0,0.0"}) {
    const std::string e = errorOf(kMinimalHeader + "0,0,0,1,0,0,0\n" + tail);
    EXPECT_NE(e.find("log.csv:3: truncated last line"), std::string::npos) << tail << ": " << e;
  }
}

TEST(MeasurementLog, DuplicateTimeStampNamesBothLines) {
  const std::string e =
      errorOf(kMinimalHeader + "0,0,0,1,0,0,0\n0.2,0,0,1,0,0,0\n0.2,0,0,1,0,0,0\n");
  EXPECT_NE(e.find("log.csv:4:1: duplicate time stamp t_s 0.2 (also on line 3)"), std::string::npos)
      << e;
}

TEST(MeasurementLog, TimeGoingBackwardsNamesBothLines) {
  const std::string e =
      errorOf(kMinimalHeader + "0,0,0,1,0,0,0\n0.4,0,0,1,0,0,0\n0.2,0,0,1,0,0,0\n");
  EXPECT_NE(e.find("log.csv:4:1: time goes backwards: t_s 0.2 after 0.4 on line 3"),
            std::string::npos)
      << e;
}

TEST(MeasurementLog, EmptyFileIsRefused) {
  EXPECT_NE(errorOf("").find("log.csv: empty measurement log"), std::string::npos);
  EXPECT_NE(errorOf("\n\n").find("log.csv: empty measurement log"), std::string::npos);
}

TEST(MeasurementLog, FileOverTheSizeLimitIsRefusedBeforeItIsRead) {
  const fs::path p = fs::path(::testing::TempDir()) / "ft_log_size.csv";
  { std::ofstream(p) << kMinimalHeader << "0,0,0,1,0,0,0\n"; }
  const std::uintmax_t size = fs::file_size(p);
  EXPECT_EQ(readMeasurementLog(p.string(), size).samples.size(), 1u);
  try {
    readMeasurementLog(p.string(), size - 1);
    ADD_FAILURE() << "a log over the limit was read";
  } catch (const MeasurementLogError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ": " + std::to_string(size) +
                                         " bytes, more than a measurement log may have"),
              std::string::npos)
        << e.what();
  }
  fs::remove(p);
}

TEST(MeasurementLog, MissingFileIsNamed) {
  try {
    readMeasurementLog("/nonexistent/log.csv");
    ADD_FAILURE() << "no error";
  } catch (const MeasurementLogError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/log.csv: cannot open the file"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ft
