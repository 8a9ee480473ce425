#include "terrain/terrain.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "engine/avx2_target.h"
#include "engine/ocp/dispatched_kernels.h"
#include "engine/random.h"

namespace ft {
namespace {

void require(bool ok, const char* option, const std::string& expected, double found) {
  if (!ok) {
    throw std::invalid_argument(std::string("terrain option ") + option + ": expected " + expected +
                                ", found " + std::to_string(found));
  }
}

/// rows[r][i] += a[i] c[r] + b[i] s[r] for the rows of a block, r < nr, i < n: the baseline,
/// two lanes where the compiler vectorizes it.
void addWavesBaseline(double* const* rows, int nr, const double* a, const double* b,
                      const double* c, const double* s, int n) {
  for (int r = 0; r < nr; ++r) {
    double* row = rows[r];
    const double cr = c[r], sr = s[r];
    for (int i = 0; i < n; ++i) row[i] += a[i] * cr + b[i] * sr;
  }
}

#if FT_AVX2_KERNELS
// AVX2 without FMA: each product and sum rounded as in the baseline, in the same order, so both
// give the same bits.
FT_BEGIN_AVX2_TARGET
void addWavesAvx2(double* const* rows, int nr, const double* a, const double* b, const double* c,
                  const double* s, int n) {
  for (int r = 0; r < nr; ++r) {
    double* row = rows[r];
    const __m256d c4 = _mm256_set1_pd(c[r]), s4 = _mm256_set1_pd(s[r]);
    int i = 0;
    for (; i + 4 <= n; i += 4) {
      const __m256d t = _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(a + i), c4),
                                      _mm256_mul_pd(_mm256_loadu_pd(b + i), s4));
      _mm256_storeu_pd(row + i, _mm256_add_pd(_mm256_loadu_pd(row + i), t));
    }
    for (; i < n; ++i) row[i] += a[i] * c[r] + b[i] * s[r];
  }
}
FT_END_AVX2_TARGET
#endif

}  // namespace

void validate(const TerrainOptions& o) {
  require(o.size_x_m > 0.0, "size_x_m", "> 0", o.size_x_m);
  require(o.size_y_m > 0.0, "size_y_m", "> 0", o.size_y_m);
  require(o.size_x_m * o.size_y_m <= kMaxFieldArea_m2, "size_x_m * size_y_m",
          "<= " + std::to_string(kMaxFieldArea_m2) + " m^2", o.size_x_m * o.size_y_m);
  require(o.cell_m > 0.0 && o.cell_m <= 1.0, "cell_m", "in (0, 1]", o.cell_m);
  require(o.size_x_m >= 2.0 * o.cell_m, "size_x_m", ">= 2 cell_m", o.size_x_m);
  require(o.size_y_m >= 2.0 * o.cell_m, "size_y_m", ">= 2 cell_m", o.size_y_m);
  require(o.bump_rms_m >= 0.0 && o.bump_rms_m <= 0.5, "bump_rms_m", "in [0, 0.5]", o.bump_rms_m);
  require(o.wavelength_min_m >= 2.0 * o.cell_m, "wavelength_min_m", ">= 2 cell_m",
          o.wavelength_min_m);
  require(o.wavelength_max_m >= o.wavelength_min_m, "wavelength_max_m", ">= wavelength_min_m",
          o.wavelength_max_m);
  require(o.bump_components >= 1, "bump_components", ">= 1", o.bump_components);
  require(o.waviness >= 1.0 && o.waviness <= 4.0, "waviness", "in [1, 4]", o.waviness);
  require(std::abs(o.slope) <= 0.5, "slope", "|slope| <= 0.5", o.slope);
  require(std::abs(o.side_slope) <= 0.5, "side_slope", "|side_slope| <= 0.5", o.side_slope);
  require(o.patch_fraction >= 0.0 && o.patch_fraction <= 0.9, "patch_fraction", "in [0, 0.9]",
          o.patch_fraction);
  require(o.patch_radius_min_m > 0.0, "patch_radius_min_m", "> 0", o.patch_radius_min_m);
  require(o.patch_radius_max_m >= o.patch_radius_min_m, "patch_radius_max_m",
          ">= patch_radius_min_m", o.patch_radius_max_m);
  require(o.soil_cell_m > 0.0, "soil_cell_m", "> 0", o.soil_cell_m);
  for (const SoilParams& s : o.soils) {
    require(s.shear_modulus_m > 0.0, "soils[].shear_modulus_m", "> 0", s.shear_modulus_m);
    require(s.friction_coefficient > 0.0, "soils[].friction_coefficient", "> 0",
            s.friction_coefficient);
    require(s.cohesion_pa >= 0.0, "soils[].cohesion_pa", ">= 0", s.cohesion_pa);
    require(s.friction_angle_rad >= 0.0 && s.friction_angle_rad < M_PI / 2,
            "soils[].friction_angle_rad", "in [0, pi/2)", s.friction_angle_rad);
    require(s.rolling_resistance >= 0.0, "soils[].rolling_resistance", ">= 0",
            s.rolling_resistance);
    require(s.draft_factor >= 0.0, "soils[].draft_factor", ">= 0", s.draft_factor);
  }
}

Terrain::Terrain(const TerrainOptions& options) : options_(options) {
  validate(options_);
  cols_ = static_cast<int>(std::lround(options_.size_x_m / options_.cell_m)) + 1;
  rows_ = static_cast<int>(std::lround(options_.size_y_m / options_.cell_m)) + 1;
  inv_cell_ = 1.0 / options_.cell_m;
  // The grid is centred on the field centre, so the Bullet shape's local origin (the centre of its
  // AABB) sits at L = (0, 0, mid-height).
  x0_m_ = options_.centre_x_m - 0.5 * (cols_ - 1) * options_.cell_m;
  y0_m_ = options_.centre_y_m - 0.5 * (rows_ - 1) * options_.cell_m;
  max_fx_ = std::nextafter(static_cast<double>(cols_ - 1), 0.0);
  max_fy_ = std::nextafter(static_cast<double>(rows_ - 1), 0.0);
  generateHeights();
  generateSoil();
}

std::vector<BumpWave> bumpWaves(const TerrainOptions& o) {
  RandomStream rng(o.seed, "terrain.bumps");
  std::vector<BumpWave> waves(static_cast<std::size_t>(std::max(0, o.bump_components)));
  const double log_min = std::log(o.wavelength_min_m), log_max = std::log(o.wavelength_max_m);
  for (BumpWave& w : waves) {
    const double lambda = std::exp(log_min + (log_max - log_min) * rng.uniform());
    const double dir = 2.0 * M_PI * rng.uniform();
    w.phase = 2.0 * M_PI * rng.uniform();
    w.amp = std::pow(lambda, 0.5 * (o.waviness - 1.0));
    w.kx = 2.0 * M_PI / lambda * std::cos(dir);
    w.ky = 2.0 * M_PI / lambda * std::sin(dir);
  }
  return waves;
}

void Terrain::generateHeights() {
  const TerrainOptions& o = options_;
  const std::size_t n = static_cast<std::size_t>(cols_) * rows_;
  std::vector<double, HugePageAllocator<double>> bump(n, 0.0);
  if (o.bump_rms_m > 0.0) {
    const std::vector<BumpWave> waves = bumpWaves(o);
    const int K = static_cast<int>(waves.size());
    // Per wave k, along the columns: amp sin(kx x + phase) and amp cos(kx x + phase).
    std::vector<double, HugePageAllocator<double>> sx(static_cast<std::size_t>(K) * cols_),
        cx(sx.size());
    for (int k = 0; k < K; ++k) {
      const BumpWave& w = waves[k];
      double* sxk = sx.data() + static_cast<std::size_t>(k) * cols_;
      double* cxk = cx.data() + static_cast<std::size_t>(k) * cols_;
      for (int i = 0; i < cols_; ++i) {
        const double a = w.kx * (i * o.cell_m) + w.phase;
        sxk[i] = w.amp * std::sin(a);
        cxk[i] = w.amp * std::cos(a);
      }
    }
    // sin(kx x + ky y + phase) = sin(kx x + phase) cos(ky y) + cos(kx x + phase) sin(ky y):
    // separable, two multiply-adds per grid point and component. Each point sums its components
    // in the order k = 0, 1, ..., starting from 0; the rows go in blocks of kBlock, all components
    // for one block before the next, so that the block stays in the first-level cache while the
    // columns' tables stream through it once per block instead of the whole grid once per
    // component.
    constexpr int kBlock = 4;
    const bool avx2 = options_.avx2_kernels && ocp::kernels::avx2Available();
    std::vector<double> cy(static_cast<std::size_t>(K) * kBlock), sy(cy.size());
    for (int j0 = 0; j0 < rows_; j0 += kBlock) {
      const int nr = std::min(kBlock, rows_ - j0);
      for (int k = 0; k < K; ++k) {
        for (int r = 0; r < nr; ++r) {
          const double a = waves[k].ky * ((j0 + r) * o.cell_m);
          sy[static_cast<std::size_t>(k) * kBlock + r] = std::sin(a);
          cy[static_cast<std::size_t>(k) * kBlock + r] = std::cos(a);
        }
      }
      double* block = bump.data() + static_cast<std::size_t>(j0) * cols_;
      double* rows[kBlock];
      for (int r = 0; r < nr; ++r) rows[r] = block + static_cast<std::size_t>(r) * cols_;
      for (int k = 0; k < K; ++k) {
        const double* sxk = sx.data() + static_cast<std::size_t>(k) * cols_;
        const double* cxk = cx.data() + static_cast<std::size_t>(k) * cols_;
        const double* cyk = cy.data() + static_cast<std::size_t>(k) * kBlock;
        const double* syk = sy.data() + static_cast<std::size_t>(k) * kBlock;
        if (avx2) {
#if FT_AVX2_KERNELS
          addWavesAvx2(rows, nr, sxk, cxk, cyk, syk, cols_);
#endif
        } else {
          addWavesBaseline(rows, nr, sxk, cxk, cyk, syk, cols_);
        }
      }
    }
    double mean = 0.0;
    for (double v : bump) mean += v;
    mean /= static_cast<double>(n);
    double var = 0.0;
    for (double& v : bump) {
      v -= mean;
      var += v * v;
    }
    const double rms = std::sqrt(var / static_cast<double>(n));
    const double scale = rms > 0.0 ? o.bump_rms_m / rms : 0.0;
    for (double& v : bump) v *= scale;
  }
  heights_.resize(n);
  min_h_ = 1e300;
  max_h_ = -1e300;
  for (int j = 0; j < rows_; ++j) {
    const double y = y0_m_ + j * o.cell_m - o.centre_y_m;
    for (int i = 0; i < cols_; ++i) {
      const double x = x0_m_ + i * o.cell_m - o.centre_x_m;
      const std::size_t idx = static_cast<std::size_t>(j) * cols_ + i;
      const float h = static_cast<float>(o.slope * x + o.side_slope * y + bump[idx]);
      heights_[idx] = h;
      min_h_ = std::min(min_h_, static_cast<double>(h));
      max_h_ = std::max(max_h_, static_cast<double>(h));
    }
  }
}

void Terrain::generateSoil() {
  const TerrainOptions& o = options_;
  soil_cols_ = std::max(1, static_cast<int>(std::ceil(o.size_x_m / o.soil_cell_m)));
  soil_rows_ = std::max(1, static_cast<int>(std::ceil(o.size_y_m / o.soil_cell_m)));
  const std::size_t n = static_cast<std::size_t>(soil_cols_) * soil_rows_;
  soil_.assign(n, static_cast<std::uint8_t>(o.base_soil));
  patch_coverage_ = 0.0;
  if (o.patch_fraction <= 0.0 || o.patch_soil == o.base_soil) return;
  RandomStream rng(o.seed, "terrain.patches");
  std::size_t covered = 0;
  const std::size_t target = static_cast<std::size_t>(o.patch_fraction * static_cast<double>(n));
  // Discs at uniform random centres until the coverage is reached; a bounded number of tries, so
  // that a fraction near the cap cannot loop for long.
  for (int tries = 0; covered < target && tries < 100000; ++tries) {
    const double cx = rng.uniform(0.0, o.size_x_m), cy = rng.uniform(0.0, o.size_y_m);
    const double r = rng.uniform(o.patch_radius_min_m, o.patch_radius_max_m);
    const int i0 = std::max(0, static_cast<int>((cx - r) / o.soil_cell_m));
    const int i1 = std::min(soil_cols_ - 1, static_cast<int>((cx + r) / o.soil_cell_m));
    const int j0 = std::max(0, static_cast<int>((cy - r) / o.soil_cell_m));
    const int j1 = std::min(soil_rows_ - 1, static_cast<int>((cy + r) / o.soil_cell_m));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double dx = (i + 0.5) * o.soil_cell_m - cx, dy = (j + 0.5) * o.soil_cell_m - cy;
        std::uint8_t& cell = soil_[static_cast<std::size_t>(j) * soil_cols_ + i];
        if (dx * dx + dy * dy <= r * r && cell != static_cast<std::uint8_t>(o.patch_soil)) {
          cell = static_cast<std::uint8_t>(o.patch_soil);
          ++covered;
        }
      }
    }
  }
  patch_coverage_ = static_cast<double>(covered) / static_cast<double>(n);
}

}  // namespace ft
