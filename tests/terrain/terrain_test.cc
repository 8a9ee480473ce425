#include "terrain/terrain.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "engine/ocp/dispatched_kernels.h"

namespace ft {
namespace {

TerrainOptions smallField() {
  TerrainOptions o;
  o.size_x_m = 20.0;
  o.size_y_m = 16.0;
  o.centre_x_m = 3.0;
  o.centre_y_m = -2.0;
  return o;
}

TEST(TerrainTest, GridCoversTheFieldCentredOnItsCentre) {
  const Terrain t(smallField());
  EXPECT_EQ(t.cols(), 201);
  EXPECT_EQ(t.rows(), 161);
  EXPECT_NEAR(t.x0_m(), 3.0 - 10.0, 1e-12);
  EXPECT_NEAR(t.y0_m(), -2.0 - 8.0, 1e-12);
  EXPECT_EQ(t.origin(), Eigen::Vector3d(3.0, -2.0, 0.0));
}

TEST(TerrainTest, BumpRmsMatchesTheOption) {
  const Terrain t(smallField());
  double sum = 0.0, sum2 = 0.0;
  for (float h : t.heights()) {
    sum += h;
    sum2 += static_cast<double>(h) * h;
  }
  const double n = static_cast<double>(t.heights().size());
  const double rms = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(rms, 0.03, 1e-6);
}

// The bumps lie in the 0.5-5 m band: the height's gradient RMS is bounded by the band's extreme
// wavenumbers times the RMS height.
TEST(TerrainTest, BumpSlopesLieWithinTheWavelengthBand) {
  const Terrain t(smallField());
  double g2 = 0.0;
  int n = 0;
  for (double y = -8.0; y < 4.0; y += 0.037) {
    for (double x = -5.0; x < 11.0; x += 0.041) {
      const TerrainSample s = t.sample(x, y);
      g2 += s.dzdx * s.dzdx + s.dzdy * s.dzdy;
      ++n;
    }
  }
  const double grad_rms = std::sqrt(g2 / n);
  EXPECT_GT(grad_rms, 0.03 * 2.0 * M_PI / 5.0);
  EXPECT_LT(grad_rms, 0.03 * 2.0 * M_PI / 0.5);
}

TEST(TerrainTest, BilinearQueryIsExactOnAPlane) {
  TerrainOptions o = smallField();
  o.bump_rms_m = 0.0;
  o.slope = 0.1;
  o.side_slope = -0.05;
  const Terrain t(o);
  for (double x : {-6.93, 0.0, 3.0, 7.77}) {
    for (double y : {-9.5, -2.0, 1.234}) {
      const TerrainSample s = t.sample(x, y);
      EXPECT_NEAR(s.height_m, 0.1 * (x - 3.0) - 0.05 * (y + 2.0), 2e-6);
      EXPECT_NEAR(s.dzdx, 0.1, 1e-5);
      EXPECT_NEAR(s.dzdy, -0.05, 1e-5);
      const Eigen::Vector3d n = s.normal();
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      EXPECT_NEAR(n.x() / n.z(), -0.1, 1e-5);
    }
  }
}

TEST(TerrainTest, GradientMatchesFiniteDifferencesInsideACell) {
  const Terrain t(smallField());
  const double h = 1e-5;
  for (double x : {0.0123, 1.4567, 5.55}) {
    for (double y : {-3.0321, 0.777}) {
      const TerrainSample s = t.sample(x, y);
      EXPECT_NEAR(s.dzdx, (t.height(x + h, y) - t.height(x - h, y)) / (2 * h), 1e-6);
      EXPECT_NEAR(s.dzdy, (t.height(x, y + h) - t.height(x, y - h)) / (2 * h), 1e-6);
    }
  }
}

TEST(TerrainTest, QueryOutsideTheGridClampsToTheEdge) {
  const Terrain t(smallField());
  EXPECT_NEAR(t.height(-100.0, 0.0), t.height(t.x0_m(), 0.0), 1e-7);
  EXPECT_NEAR(t.height(100.0, 100.0), t.heights().back(), 1e-7);
}

TEST(TerrainTest, SameSeedSameFieldOtherSeedOtherField) {
  TerrainOptions o = smallField();
  o.patch_fraction = 0.3;
  const Terrain a(o), b(o);
  EXPECT_EQ(a.heights(), b.heights());
  o.seed = 2;
  const Terrain c(o);
  EXPECT_NE(a.heights(), c.heights());
}

TEST(TerrainTest, PatchesCoverTheRequestedFraction) {
  TerrainOptions o = smallField();
  o.patch_fraction = 0.25;
  const Terrain t(o);
  EXPECT_GE(t.patchCoverage(), 0.25);
  EXPECT_LT(t.patchCoverage(), 0.35);
  int mud = 0, n = 0;
  for (double y = -9.9; y < 5.9; y += 0.5) {
    for (double x = -6.9; x < 12.9; x += 0.5) {
      mud += t.soilAt(x, y) == SoilType::kMud;
      ++n;
    }
  }
  EXPECT_NEAR(static_cast<double>(mud) / n, t.patchCoverage(), 0.05);
  o.patch_fraction = 0.0;
  EXPECT_EQ(Terrain(o).sample(0.0, 0.0).soil, SoilType::kWetGrass);
}

TEST(TerrainTest, BadOptionIsNamed) {
  TerrainOptions o = smallField();
  o.cell_m = -1.0;
  try {
    Terrain t(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cell_m"), std::string::npos);
  }
}

/// The grid summed wave by wave over the whole grid, the most direct order of the sum: each
/// point adds its waves' terms one after the other from 0, then the bumps are centred and scaled
/// to their RMS.
std::vector<float> heightsWaveByWave(const TerrainOptions& o, int cols, int rows, double x0,
                                     double y0) {
  const std::size_t n = static_cast<std::size_t>(cols) * rows;
  std::vector<double> bump(n, 0.0);
  for (const BumpWave& w : bumpWaves(o)) {
    for (int j = 0; j < rows; ++j) {
      const double cy = std::cos(w.ky * (j * o.cell_m)), sy = std::sin(w.ky * (j * o.cell_m));
      for (int i = 0; i < cols; ++i) {
        const double a = w.kx * (i * o.cell_m) + w.phase;
        bump[static_cast<std::size_t>(j) * cols + i] +=
            (w.amp * std::sin(a)) * cy + (w.amp * std::cos(a)) * sy;
      }
    }
  }
  double mean = 0.0, var = 0.0;
  for (double v : bump) mean += v;
  mean /= static_cast<double>(n);
  for (double& v : bump) {
    v -= mean;
    var += v * v;
  }
  const double scale = o.bump_rms_m / std::sqrt(var / static_cast<double>(n));
  std::vector<float> h(n);
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const std::size_t idx = static_cast<std::size_t>(j) * cols + i;
      h[idx] = static_cast<float>(o.slope * (x0 + i * o.cell_m - o.centre_x_m) +
                                  o.side_slope * (y0 + j * o.cell_m - o.centre_y_m) +
                                  bump[idx] * scale);
    }
  }
  return h;
}

// The generator sums the waves in blocks of rows, on two or four lanes; every point keeps the
// order of its sum, so the grid has the bits of the direct sum, on both paths and with a last
// block of fewer rows (163 rows).
TEST(TerrainTest, TheBlockedWaveSumGivesTheBitsOfTheWaveByWaveSum) {
  TerrainOptions o = smallField();
  o.size_y_m = 16.2;
  o.slope = 0.05;
  o.side_slope = -0.02;
  // Without AVX2 on this CPU both passes take the baseline kernels.
  for (const bool avx2 : {true, false}) {
    o.avx2_kernels = avx2;
    const Terrain t(o);
    ASSERT_EQ(t.rows() % 4, 3);
    const std::vector<float> ref = heightsWaveByWave(o, t.cols(), t.rows(), t.x0_m(), t.y0_m());
    ASSERT_EQ(t.heights().size(), ref.size());
    EXPECT_EQ(std::memcmp(t.heights().data(), ref.data(), ref.size() * sizeof(float)), 0)
        << (avx2 && ocp::kernels::avx2Available() ? "AVX2 kernels" : "baseline kernels");
  }
}

// Generation of the default 60 x 80 m field at 0.1 m must not matter in a batch.
TEST(TerrainTest, DefaultFieldGeneratesQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  const Terrain t{TerrainOptions{}};
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(t.cols(), 601);
  EXPECT_EQ(t.rows(), 801);
  EXPECT_LT(s, 1.0);
  RecordProperty("generation_s", std::to_string(s));
}

}  // namespace
}  // namespace ft
