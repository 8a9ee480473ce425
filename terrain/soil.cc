#include "terrain/soil.h"

#include <cmath>

namespace ft {
namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

const char* soilName(SoilType t) {
  switch (t) {
    case SoilType::kDryGrass:
      return "dry";
    case SoilType::kWetGrass:
      return "wet";
    case SoilType::kMud:
      return "mud";
    case SoilType::kHard:
      return "hard";
  }
  return "unknown";
}

std::optional<SoilType> soilFromName(std::string_view name) {
  for (int i = 0; i < kSoilTypes; ++i) {
    const auto t = static_cast<SoilType>(i);
    if (name == soilName(t)) return t;
  }
  return std::nullopt;
}

// Sources of the presets. They are representative values picked within the published ranges, not
// measurements of the paper's field (the paper reports none):
// - c, phi: J.Y. Wong, Theory of Ground Vehicles (4th ed., 2008), Table 2.3 (Bekker-type terrain
//   values): loams and sandy loams c = 1.4–9.7 kPa, phi = 20–38 deg; wet clayey soils c = 2–4 kPa
//   with phi = 10–13 deg.
// - K: Wong (2008) Sec. 2.4: shear deformation modulus about 1 cm for firm sandy terrain, up to
//   about 2.5 cm for loose or wet mineral soils, 0.6 cm for clay at maximum compaction; organic
//   surface mats (sod, muskeg) larger. Janosi & Hanamoto (1961) for the shear curve itself.
// - mu_s: tire–grass traction on wet grass 0.2–0.35 (DESIGN.md section 6), dry turf about 0.5–0.6;
//   rubber on dry concrete about 0.8 (the `hard` test surface).
// - rolling resistance: ASABE D497 (Brixius 1987 traction equations): firm soil 0.04–0.05, tilled
// or
//   soft soil 0.07–0.12; concrete 0.01–0.02.
// - draft factor: ASABE D497 gives implement draft as F_i (A + B S + C S^2) W T; tine draft grows
//   with soil strength, so firmer dry soil draws more and saturated soil slightly less than the
//   wet-grass reference of the paper's weeding.
SoilParams soilPreset(SoilType t) {
  SoilParams p;
  switch (t) {
    case SoilType::kDryGrass:
      p.cohesion_pa = 4.0e3;
      p.friction_angle_rad = 30.0 * kDeg;
      p.shear_modulus_m = 0.005;  // firmer than the wet sward below
      p.friction_coefficient = 0.55;
      p.rolling_resistance = 0.04;
      p.draft_factor = 1.15;
      break;
    case SoilType::kWetGrass:
      // Calibrated to the paper's field, the only measurement of it there is: the MHE's kappa
      // stayed close to 1 (Sec. 6), "a very low influence of slip". With K = 1.5 cm and mu_s = 0.30
      // this tractor pulling the weeder slipped 17 % on average (kappa_mean 0.83) and its slip
      // ran away whenever the controller asked for more wheel speed. A grass sward binds the top
      // soil with its roots, so the thrust builds over a short shear displacement: K = 0.6 cm (the
      // firm end of Wong's range) and mu_s = 0.35 (the top of the wet-grass range) give
      // kappa_mean 0.955 and mu_mean 0.95 in the paper scenario (seed 1, true state fed back).
      p.cohesion_pa = 2.0e3;
      p.friction_angle_rad = 18.0 * kDeg;
      p.shear_modulus_m = 0.006;
      p.friction_coefficient = 0.35;
      p.rolling_resistance = 0.05;
      p.draft_factor = 1.0;
      break;
    case SoilType::kMud:
      p.cohesion_pa = 2.0e3;
      p.friction_angle_rad = 10.0 * kDeg;
      p.shear_modulus_m = 0.016;
      p.friction_coefficient = 0.28;
      p.rolling_resistance = 0.06;
      p.draft_factor = 0.7;
      break;
    case SoilType::kHard:
      p.cohesion_pa = 0.0;
      p.friction_angle_rad = 40.0 * kDeg;
      p.shear_modulus_m = 0.002;
      p.friction_coefficient = 0.80;
      p.rolling_resistance = 0.015;
      p.draft_factor = 1.0;
      break;
  }
  return p;
}

SoilTable defaultSoilTable() {
  SoilTable table;
  for (int i = 0; i < kSoilTypes; ++i) table[i] = soilPreset(static_cast<SoilType>(i));
  return table;
}

}  // namespace ft
