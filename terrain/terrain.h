#pragma once
// The field: a seeded height field of bumps on an optional uniform slope, and a soil map of
// patches, with one direct bilinear height/gradient/soil query used by the tires and by the
// renderer (docs/design.md, section 8).
// Frames: the scenario frame W (x east, y north, z up), in which the reference, the truth and the
// sensors live, in double. The Bullet world frame L is W shifted by origin() — the field's centre —
// so that single-precision Bullet keeps its resolution (L = W - origin, z unchanged). SI units.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/huge_pages.h"
#include "terrain/soil.h"

namespace ft {

/// Largest field a terrain covers [m^2] (25 ha, e.g. 500 m x 500 m): the height grid's 0.1 m
/// cells and their collision shape take about 750 MB per km^2, so the cap keeps a field under
/// about 200 MB.
inline constexpr double kMaxFieldArea_m2 = 2.5e5;

/// Options of the field. Defaults cover the paper pattern (x -6..37 m, y -7..52 m) with margins.
struct TerrainOptions {
  std::uint64_t seed = 1;         ///< terrain seed (bumps and patches) [-]
  double size_x_m = 60.0;         ///< extent east [m], > 0
  double size_y_m = 80.0;         ///< extent north [m], > 0
  double centre_x_m = 15.0;       ///< field centre in W = the Bullet origin [m]
  double centre_y_m = 22.5;       ///< [m]
  double cell_m = 0.1;            ///< grid spacing [m], (0, 1]
  double bump_rms_m = 0.03;       ///< RMS height of the bumps [m], >= 0 (0: smooth)
  double wavelength_min_m = 0.5;  ///< shortest bump wavelength [m], >= 2 cell_m
  double wavelength_max_m = 5.0;  ///< longest bump wavelength [m], >= wavelength_min_m
  int bump_components = 96;       ///< random-phase plane waves summed [-], >= 1
  /// Waviness w of the displacement PSD G(n) ~ n^-w (ISO 8608 roads: w = 2; off-road terrain
  /// measurements 2-3.5) [-], in [1, 4].
  double waviness = 3.0;
  double slope = 0.0;                        ///< uniform dz/dx [-], |slope| <= 0.5
  double side_slope = 0.0;                   ///< uniform dz/dy [-], |side_slope| <= 0.5
  SoilType base_soil = SoilType::kWetGrass;  ///< soil outside the patches
  SoilType patch_soil = SoilType::kMud;      ///< soil of the patches
  double patch_fraction = 0.0;      ///< share of the field covered by patches [-], [0, 0.9]
  double patch_radius_min_m = 1.5;  ///< patch radius range [m]
  double patch_radius_max_m = 5.0;
  double soil_cell_m = 0.5;              ///< resolution of the soil map [m]
  SoilTable soils = defaultSoilTable();  ///< parameters per soil type
  /// Sum the bumps' waves with four-lane AVX2 kernels where the CPU has them; the same bits as
  /// the two-lane path (false forces it, for the test that checks exactly that).
  bool avx2_kernels = true;
};

/// One plane wave of the bumps before their scaling to bump_rms_m: amp sin(kx x + ky y + phase),
/// x and y from the grid's first point [m].
struct BumpWave {
  double amp = 0.0;    ///< [-], scaled with all the others later
  double kx = 0.0;     ///< [rad/m]
  double ky = 0.0;     ///< [rad/m]
  double phase = 0.0;  ///< [rad]
};
/// The bump_components waves of a terrain, drawn from its seed in order.
std::vector<BumpWave> bumpWaves(const TerrainOptions& options);

/// The height grid, row-major, in huge pages where the system has them (engine/huge_pages.h).
using HeightGrid = std::vector<float, HugePageAllocator<float>>;

/// Result of one query at a point.
struct TerrainSample {
  double height_m = 0.0;  ///< z of the surface [m]
  double dzdx = 0.0;      ///< surface gradient [-]
  double dzdy = 0.0;
  SoilType soil = SoilType::kWetGrass;
  /// Upward unit normal of the surface.
  Eigen::Vector3d normal() const {
    const double inv = 1.0 / std::sqrt(1.0 + dzdx * dzdx + dzdy * dzdy);
    return Eigen::Vector3d(-dzdx * inv, -dzdy * inv, inv);
  }
};

/// Throws std::invalid_argument naming the option when the options are out of range (the area
/// size_x_m size_y_m above kMaxFieldArea_m2 included).
void validate(const TerrainOptions& o);

/// The generated field. Immutable after construction; the query is const and allocation-free.
/// Heights: h(x, y) = slope (x - cx) + side_slope (y - cy) + b(x, y), where b is a sum of plane
/// waves with isotropic random directions, wavelengths log-uniform in the band, amplitudes
/// proportional to wavelength^((w - 1) / 2) (a displacement PSD G(n) ~ n^-w: equal power per
/// log band at w = 1) and random phases, scaled so that its RMS over the grid is exactly
/// bump_rms_m.
class Terrain {
 public:
  explicit Terrain(const TerrainOptions& options);

  /// Height, gradient and soil at (x, y) in W by bilinear lookup; points outside the grid clamp to
  /// its edge. A few ns.
  TerrainSample sample(double x_m, double y_m) const {
    TerrainSample s;
    heightAndGradient(x_m, y_m, s.height_m, s.dzdx, s.dzdy);
    s.soil = soilAt(x_m, y_m);
    return s;
  }
  /// Height and gradient only (the tires' inner loop).
  void heightAndGradient(double x_m, double y_m, double& h, double& dzdx, double& dzdy) const {
    double fx = (x_m - x0_m_) * inv_cell_;
    double fy = (y_m - y0_m_) * inv_cell_;
    fx = fx < 0.0 ? 0.0 : (fx > max_fx_ ? max_fx_ : fx);
    fy = fy < 0.0 ? 0.0 : (fy > max_fy_ ? max_fy_ : fy);
    const int i = static_cast<int>(fx);
    const int j = static_cast<int>(fy);
    const double tx = fx - i, ty = fy - j;
    const float* p = heights_.data() + static_cast<std::size_t>(j) * cols_ + i;
    const double h00 = p[0], h10 = p[1], h01 = p[cols_], h11 = p[cols_ + 1];
    const double a = h00 + tx * (h10 - h00);
    const double b = h01 + tx * (h11 - h01);
    h = a + ty * (b - a);
    dzdx = ((1.0 - ty) * (h10 - h00) + ty * (h11 - h01)) * inv_cell_;
    dzdy = (b - a) * inv_cell_;
  }
  double height(double x_m, double y_m) const {
    double h, gx, gy;
    heightAndGradient(x_m, y_m, h, gx, gy);
    return h;
  }
  /// Soil at (x, y) (nearest cell of the soil map).
  SoilType soilAt(double x_m, double y_m) const {
    int i = static_cast<int>(std::floor((x_m - x0_m_) / options_.soil_cell_m));
    int j = static_cast<int>(std::floor((y_m - y0_m_) / options_.soil_cell_m));
    i = i < 0 ? 0 : (i >= soil_cols_ ? soil_cols_ - 1 : i);
    j = j < 0 ? 0 : (j >= soil_rows_ ? soil_rows_ - 1 : j);
    return static_cast<SoilType>(soil_[static_cast<std::size_t>(j) * soil_cols_ + i]);
  }
  const SoilParams& soilParams(SoilType t) const { return options_.soils[static_cast<int>(t)]; }

  const TerrainOptions& options() const { return options_; }
  int cols() const { return cols_; }     ///< grid points along x
  int rows() const { return rows_; }     ///< grid points along y
  double x0_m() const { return x0_m_; }  ///< W x of grid column 0 [m]
  double y0_m() const { return y0_m_; }  ///< W y of grid row 0 [m]
  /// Raw heights, row-major (row = y index), for the Bullet shape and the renderer.
  const HeightGrid& heights() const { return heights_; }
  double minHeight() const { return min_h_; }
  double maxHeight() const { return max_h_; }
  /// Bullet origin in W (the field's centre, z = 0).
  Eigen::Vector3d origin() const {
    return Eigen::Vector3d(options_.centre_x_m, options_.centre_y_m, 0);
  }
  /// Fraction of soil-map cells covered by patches.
  double patchCoverage() const { return patch_coverage_; }
  /// Version of the generator, recorded in scenario.yaml so a run says which terrain it saw.
  static std::string generatorVersion() { return "ft-terrain-1"; }

 private:
  void generateHeights();
  void generateSoil();

  TerrainOptions options_;
  int cols_ = 0, rows_ = 0;
  double x0_m_ = 0.0, y0_m_ = 0.0, inv_cell_ = 10.0;
  double max_fx_ = 0.0, max_fy_ = 0.0;  // largest fractional index with a cell to its right
  HeightGrid heights_;
  double min_h_ = 0.0, max_h_ = 0.0;
  int soil_cols_ = 0, soil_rows_ = 0;
  std::vector<std::uint8_t> soil_;
  double patch_coverage_ = 0.0;
};

}  // namespace ft
