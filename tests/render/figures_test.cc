// The paper's figures from a short recorded run: a synthetic run directory written here, with the
// columns of experiments/run.cc, invalid GPS fixes, NaNs as printf writes them, and an estimate
// that differs from the truth.
#include "render/figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/render/png_image.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

constexpr double kTs_s = 0.2;
constexpr int kSamples = 151;             // 0 to 30 s
constexpr double kMinInkFraction = 0.01;  // a figure with less ink than this is blank

const char* kHeader =
    "t_s,segment,ref_x_m,ref_y_m,true_x_m,true_y_m,est_x_m,est_y_m,true_heading_rad,"
    "est_heading_rad,true_delta_rad,est_delta_rad,true_kappa,est_kappa,true_mu,est_mu,"
    "cmd_u1_mps,cmd_u2_radps,true_u1_mps,true_u2_radps,meas_gps_x_m,meas_gps_y_m,gps_valid,"
    "meas_delta_rad,meas_u1_mps,meas_u2_radps,time_error_true_m,time_error_est_m,"
    "cross_track_true_m,qp_status,qp_iterations,active_constraints,slack_rad,fallback,"
    "est_qp_status,est_qp_iterations,est_chi2\n";

// A run along a straight strip, a headland U-turn of radius 5 m from 12 s to 20 s, and back.
void writeSyntheticRun(const fs::path& dir, bool with_summary = true) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream s(dir / "samples.csv");
  s << kHeader;
  for (int k = 0; k < kSamples; ++k) {
    const double t = k * kTs_s;
    const char* seg = t < 4.0 ? "approach" : (t >= 12.0 && t < 20.0 ? "headland" : "strip");
    double x, y, heading;
    if (t < 12.0) {
      x = 0.0, y = 1.5 * t, heading = M_PI / 2;
    } else if (t < 20.0) {
      const double a = M_PI * (t - 12.0) / 8.0;
      x = 5.0 - 5.0 * std::cos(a), y = 18.0 + 5.0 * std::sin(a), heading = M_PI / 2 - a;
    } else {
      x = 10.0, y = 18.0 - 1.5 * (t - 20.0), heading = -M_PI / 2;
    }
    const double off = 2.0 * std::exp(-t / 2.0);  // starts 2 m off the track
    const double tx = x - off, ty = y;
    const double ex = tx + 0.05 * std::sin(t), ey = ty + 0.04 * std::cos(t);
    const bool valid = !(t >= 8.0 && t < 9.0);
    const double delta = (t >= 12.0 && t < 20.0) ? 0.27 : 0.02 * std::sin(t);
    const double kappa = 0.9, mu = (t >= 12.0 && t < 20.0) ? 0.8 : std::nan("");
    char line[2048];
    std::snprintf(line, sizeof line,
                  "%.3f,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,"
                  "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%.10g,%.10g,%.10g,"
                  "%.10g,%.10g,%.10g,0,3,1,0,0,0,2,1.5\n",
                  t, seg, x, y, tx, ty, ex, ey, heading, heading + 0.02, delta, delta - 0.01, kappa,
                  1.0 - 0.1 * (1.0 - std::exp(-t)), mu, 0.85, 1.5, 0.1 * std::cos(t), 1.45,
                  0.1 * std::cos(t), valid ? tx + 0.03 : std::nan(""),
                  valid ? ty - 0.02 : std::nan(""), valid ? 1 : 0, delta + 0.01, 1.5 + 0.05,
                  0.1 * std::cos(t), off + 0.03, off + 0.05, off);
    s << line;
  }
  std::ofstream timing(dir / "timing.csv");
  timing << "t_s,mhe_estimation_us,mhe_preparation_us,nmpc_feedback_us,nmpc_preparation_us\n";
  for (int k = 0; k < kSamples; ++k) {
    timing << k * kTs_s << "," << 150 + k % 7 << "," << 800 + k % 11 << "," << 400 + k % 5 << ","
           << 1400 + k % 13 << "\n";
  }
  if (!with_summary) return;
  std::ofstream j(dir / "summary.json");
  j << R"json({"schema_version": 1, "fieldtrack_version": "fieldtrack 0.1.0 (test)",
  "scenario": {"nmpc": {"steer_angle_max_deg": 30.0, "steer_rate_max_degps": 25.0}},
  "seed": 4, "plant": "kinematic", "estimator": "mhe", "controller": "nmpc",
  "duration_s": 30.0, "tracking": {"scoring_start_s": 15.0},
  "timing_us": {
    "mhe_preparation": {"mean": 805.0, "p50": 804.0, "p99": 810.0, "max": 811.0},
    "mhe_estimation": {"mean": 153.0, "p50": 153.0, "p99": 156.0, "max": 156.0},
    "nmpc_preparation": {"mean": 1406.0, "p50": 1406.0, "p99": 1412.0, "max": 1412.0},
    "nmpc_feedback": {"mean": 402.0, "p50": 402.0, "p99": 404.0, "max": 404.0}}})json";
}

const char* kFigureNames[] = {"fig5_paths", "fig6_inputs", "fig7_estimates", "fig8_error",
                              "table1"};

class RunFigures : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ft_render_figures_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    writeSyntheticRun(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RunFigures, EveryFigureIsWrittenInEveryFormatWithItsData) {
  writeRunFigures(dir_.string());
  for (const char* name : kFigureNames) {
    for (const char* ext : {".png", ".svg", ".pdf", ".csv"}) {
      const fs::path p = dir_ / "figures" / (std::string(name) + ext);
      ASSERT_TRUE(fs::exists(p)) << p;
      EXPECT_GT(fs::file_size(p), 100u) << p;
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "figures" / "table1.md"));
}

TEST_F(RunFigures, PngsHaveTheirPhysicalSizeAndAreNotBlank) {
  writeRunFigures(dir_.string());
  const std::vector<RunFigure> figures = buildRunFigures(loadRunData(dir_.string()));
  ASSERT_EQ(figures.size(), std::size(kFigureNames));
  for (const RunFigure& f : figures) {
    const test::PngImage img =
        test::PngImage::read((dir_ / "figures" / (f.name + ".png")).string());
    EXPECT_EQ(img.width, f.figure.pixelWidth(plot::kDefaultDpi)) << f.name;
    EXPECT_EQ(img.height, f.figure.pixelHeight(plot::kDefaultDpi)) << f.name;
    EXPECT_EQ(img.width, 1039) << f.name << ": single column, 88 mm at 300 dpi";
    const double ink = static_cast<double>(img.countNonWhite()) / (img.width * img.height);
    EXPECT_GT(ink, kMinInkFraction) << f.name;
    EXPECT_LT(ink, 0.6) << f.name << ": mostly ink is not a plot";
  }
}

TEST_F(RunFigures, FiguresShowTheColoursOfTheirQuantities) {
  writeRunFigures(dir_.string());
  // Fig. 5 holds the estimate (vermillion), the GPS fixes marked invalid (reddish purple) and the
  // start (bluish green); Fig. 8 the headland shading.
  auto count = [&](const char* name, plot::Colour c) {
    const test::PngImage img = test::PngImage::read((dir_ / "figures" / name).string());
    long n = 0;
    for (const test::Rgb8& p : img.pixels) {
      n += std::abs(p.r - 255 * c.r) < 10 && std::abs(p.g - 255 * c.g) < 10 &&
           std::abs(p.b - 255 * c.b) < 10;
    }
    return n;
  };
  EXPECT_GT(count("fig5_paths.png", plot::okabe_ito::kVermillion), 200);
  EXPECT_GT(count("fig5_paths.png", plot::okabe_ito::kReddishPurple), 20);
  EXPECT_GT(count("fig5_paths.png", plot::okabe_ito::kBluishGreen), 100);
  EXPECT_GT(count("fig7_estimates.png", plot::okabe_ito::kVermillion), 200);
}

TEST_F(RunFigures, CsvBesideEachFigureHoldsWhatItPlots) {
  writeRunFigures(dir_.string());
  const CsvTable fig6 = CsvTable::read((dir_ / "figures" / "fig6_inputs.csv").string());
  EXPECT_EQ(fig6.rows(), static_cast<std::size_t>(kSamples));
  // The bounds come from the scenario in summary.json, not the paper's defaults.
  EXPECT_DOUBLE_EQ(fig6.numbers("steer_angle_max_deg")[0], 30.0);
  EXPECT_DOUBLE_EQ(fig6.numbers("steer_rate_max_degps")[0], 25.0);
  const CsvTable fig7 = CsvTable::read((dir_ / "figures" / "fig7_estimates.csv").string());
  EXPECT_TRUE(std::isnan(fig7.numbers("true_mu")[0]));           // NaN survives the round trip
  EXPECT_NEAR(fig7.numbers("true_heading_deg")[0], 90.0, 1e-6);  // %.10g
  const CsvTable fig8 = CsvTable::read((dir_ / "figures" / "fig8_error.csv").string());
  EXPECT_EQ(fig8.strings("segment")[70], "headland");  // t = 14 s
  EXPECT_EQ(fig8.numbers("headland")[70], 1.0);
  const CsvTable fig5 = CsvTable::read((dir_ / "figures" / "fig5_paths.csv").string());
  EXPECT_EQ(fig5.numbers("gps_valid")[42], 0.0);  // t = 8.4 s, in the dropout
}

TEST_F(RunFigures, Table1PutsOursBesideThePapers) {
  writeRunFigures(dir_.string());
  std::ifstream f(dir_ / "figures" / "table1.md");
  std::stringstream s;
  s << f.rdbuf();
  const std::string md = s.str();
  EXPECT_NE(md.find("| MHE preparation | 0.805 | 0.810 | 0.811 | 0.83 | 0.87 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| NMPC feedback | 0.402 | 0.404 | 0.404 | 0.43 | 1.13 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("**NMPC overall**"), std::string::npos) << md;
  const CsvTable t = CsvTable::read((dir_ / "figures" / "table1.csv").string());
  EXPECT_EQ(t.rows(), 6u);  // four phases and two overall rows
}

TEST_F(RunFigures, OnlyRecordedPhasesAppearInTable1) {
  std::ofstream j(dir_ / "summary.json");
  j << R"({"estimator": "truth", "controller": "pure_pursuit", "timing_us": {}})";
  j.close();
  writeRunFigures(dir_.string());
  const CsvTable t = CsvTable::read((dir_ / "figures" / "table1.csv").string());
  EXPECT_EQ(t.rows(), 0u);
  // Without a scenario the paper's bounds of ±35° and ±35°/s apply.
  const CsvTable fig6 = CsvTable::read((dir_ / "figures" / "fig6_inputs.csv").string());
  EXPECT_NEAR(fig6.numbers("steer_angle_max_deg")[0], 35.0, 1e-9);
}

TEST_F(RunFigures, AnIncompleteRunIsRefusedNamingTheFile) {
  writeSyntheticRun(dir_, /*with_summary=*/false);
  try {
    writeRunFigures(dir_.string());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "figures" / "fig5_paths.png"));
}

TEST_F(RunFigures, AMalformedSampleIsReportedWithFileLineAndColumn) {
  {
    std::ofstream s(dir_ / "samples.csv", std::ios::app);
    std::string bad(kHeader);
    // A row after the last one (t_s 31 s) with every other field "1" but ref_x_m (column 3)
    // garbled.
    std::string row;
    const int fields = static_cast<int>(std::count(bad.begin(), bad.end(), ',')) + 1;
    for (int c = 1; c <= fields; ++c)
      row += (c > 1 ? "," : "") + std::string(c == 1 ? "31" : c == 3 ? "1.2.3" : "1");
    s << row << "\n";
  }
  try {
    writeRunFigures(dir_.string());
    FAIL() << "expected an error";
  } catch (const CsvError& e) {
    const std::string want = "samples.csv:" + std::to_string(kSamples + 2) + ":3:";
    EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ft
