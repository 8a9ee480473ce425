#include "vehicle/gps_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ft {
namespace {

GpsErrorOptions coreOnly() {
  GpsErrorOptions o;
  o.tail_probability = 0.0;
  o.multipath_sigma_m = 0.0;
  o.float_rate_per_s = 0.0;
  o.dropout_rate_per_s = 0.0;
  return o;
}

std::vector<GpsFix> run(const GpsErrorOptions& o, int n, bool noise = true,
                        std::uint64_t seed = 7) {
  GpsSensor gps(o, noise, seed);
  std::vector<GpsFix> out;
  out.reserve(n);
  for (int k = 0; k < n; ++k) out.push_back(gps.measure(Eigen::Vector2d(1.0, 2.0), 0.2 * k, 0.2));
  return out;
}

TEST(GpsSensorTest, ScheduledFaultsActOnTheirWindowsAndLeaveTheRestBitForBit) {
  GpsErrorOptions o = coreOnly();
  o.jump_start_s = 2.0;
  o.jump_duration_s = 1.0;  // fixes 10..14
  o.jump_x_m = 3.0;
  o.jump_y_m = -4.0;
  o.float_start_s = 4.0;
  o.float_episode_s = 0.4;  // fixes 20, 21
  o.float_bias_x_m = 0.2;
  o.stale_start_s = 6.0;
  o.stale_duration_s = 0.6;  // fixes 30..32 repeat fix 29
  o.nonfinite_start_s = 8.0;
  o.nonfinite_duration_s = 0.2;  // fix 40
  const auto plain = run(coreOnly(), 50);
  const auto faulted = run(o, 50);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector2d d = faulted[k].position_m - plain[k].position_m;
    if (k >= 10 && k <= 14) {
      EXPECT_NEAR(d.x(), 3.0, 1e-12) << k;
      EXPECT_NEAR(d.y(), -4.0, 1e-12) << k;
    } else if (k == 20 || k == 21) {
      EXPECT_NEAR(d.x(), 0.2, 1e-12) << k;
      EXPECT_TRUE(faulted[k].float_solution);
    } else if (k >= 30 && k <= 32) {
      EXPECT_EQ(faulted[k].position_m, plain[29].position_m) << k;
      EXPECT_DOUBLE_EQ(faulted[k].stamp_s, 0.2 * 29) << k;
    } else if (k == 40) {
      EXPECT_FALSE(faulted[k].position_m.allFinite());
      EXPECT_TRUE(faulted[k].valid);  // a receiver that reports garbage as a fix
    } else {
      EXPECT_EQ(faulted[k].position_m, plain[k].position_m) << k;
      EXPECT_DOUBLE_EQ(faulted[k].stamp_s, 0.2 * k) << k;
    }
  }
}

TEST(GpsSensorTest, GaussianCoreHasTheConfiguredSigma) {
  const auto fixes = run(coreOnly(), 40000);
  double s2x = 0.0, s2y = 0.0, mx = 0.0;
  for (const GpsFix& f : fixes) {
    s2x += f.error_m.x() * f.error_m.x();
    s2y += f.error_m.y() * f.error_m.y();
    mx += f.error_m.x();
    EXPECT_TRUE(f.valid);
    EXPECT_NEAR((f.position_m - Eigen::Vector2d(1.0, 2.0) - f.error_m).norm(), 0.0, 1e-12);
  }
  const double n = static_cast<double>(fixes.size());
  // Standard error of a sigma estimate: sigma / sqrt(2 n) = 0.35 %.
  EXPECT_NEAR(std::sqrt(s2x / n), 0.03, 0.03 * 0.015);
  EXPECT_NEAR(std::sqrt(s2y / n), 0.03, 0.03 * 0.015);
  EXPECT_NEAR(mx / n, 0.0, 4.0 * 0.03 / std::sqrt(n));
}

TEST(GpsSensorTest, HeavyTailsAppearAtTheConfiguredRate) {
  GpsErrorOptions o = coreOnly();
  o.tail_probability = 0.05;
  o.tail_scale = 5.0;
  const auto fixes = run(o, 40000);
  int beyond = 0;
  for (const GpsFix& f : fixes) beyond += std::abs(f.error_m.x()) > 4.0 * 0.03;
  // P(|e| > 4 sigma) = 0.95 * 6.3e-5 + 0.05 * P(|N| > 0.8) = 0.05 * 0.4237 + 6e-5.
  const double expected = 0.05 * 0.42371 + 0.95 * 6.334e-5;
  const double p = static_cast<double>(beyond) / fixes.size();
  EXPECT_NEAR(p, expected, 4.0 * std::sqrt(expected / fixes.size()));
}

TEST(GpsSensorTest, MultipathDriftIsSlowAndHasTheConfiguredSigma) {
  GpsErrorOptions o = coreOnly();
  o.sigma_m = 0.0;
  o.multipath_sigma_m = 0.02;
  o.multipath_tau_s = 10.0;
  const auto fixes = run(o, 200000);
  double s2 = 0.0, c1 = 0.0;
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    s2 += fixes[k].error_m.x() * fixes[k].error_m.x();
    if (k > 0) c1 += fixes[k].error_m.x() * fixes[k - 1].error_m.x();
  }
  EXPECT_NEAR(std::sqrt(s2 / fixes.size()), 0.02, 0.02 * 0.08);
  EXPECT_NEAR(c1 / s2, std::exp(-0.2 / 10.0), 0.005);
}

TEST(GpsSensorTest, FloatEpisodesAndDropoutsOccupyTheirExpectedShare) {
  GpsErrorOptions o = coreOnly();
  o.float_rate_per_s = 1.0 / 100.0;
  o.float_duration_mean_s = 10.0;
  o.dropout_rate_per_s = 1.0 / 50.0;
  o.dropout_duration_mean_s = 2.0;
  const auto fixes = run(o, 200000);
  int floats = 0, invalid = 0;
  Eigen::Vector2d held = fixes[0].position_m;
  for (const GpsFix& f : fixes) {
    floats += f.float_solution;
    if (!f.valid) {
      ++invalid;
      EXPECT_EQ(f.position_m, held);  // a dropout repeats the last valid fix, flagged invalid
    } else {
      held = f.position_m;
    }
  }
  // Alternating renewal process: share = rate * mean / (1 + rate * mean).
  const double n = static_cast<double>(fixes.size());
  EXPECT_NEAR(floats / n, 0.1 / 1.1, 0.02);
  EXPECT_NEAR(invalid / n, 0.04 / 1.04, 0.01);
}

TEST(GpsSensorTest, ScheduledDropoutIsFlaggedAndNoiseOffIsExact) {
  GpsErrorOptions o;
  o.dropout_start_s = 1.0;
  o.dropout_duration_s = 0.6;
  const auto fixes = run(o, 20, false);
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    const double t = 0.2 * k;
    EXPECT_EQ(fixes[k].valid, !(t >= 1.0 - 1e-9 && t < 1.6 - 1e-9)) << t;
    EXPECT_EQ(fixes[k].position_m, Eigen::Vector2d(1.0, 2.0));
  }
}

TEST(GpsSensorTest, SameSeedSameErrors) {
  const auto a = run(GpsErrorOptions{}, 500), b = run(GpsErrorOptions{}, 500);
  const auto c = run(GpsErrorOptions{}, 500, true, 8);
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].position_m, b[k].position_m);
    EXPECT_EQ(a[k].valid, b[k].valid);
    differs |= a[k].position_m != c[k].position_m;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace ft
