#include "terrain/soil.h"

#include <cmath>
#include <stdexcept>
#include <string>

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
// - mu_s: tire–grass traction on wet grass 0.2–0.35 (docs/design.md, section 8), dry turf about
//   0.5–0.6; rubber on dry concrete about 0.8 (the `hard` test surface).
// - rolling resistance: ASABE D497 (Brixius 1987 traction equations): firm soil 0.04–0.05, tilled
// or
//   soft soil 0.07–0.12; concrete 0.01–0.02.
// - draft factor: ASABE D497 gives implement draft as F_i (A + B S + C S^2) W T; tine draft grows
//   with soil strength, so firmer dry soil draws more and saturated soil slightly less than the
//   wet-grass reference of the paper's weeding.
namespace {

/// One soil's preset, with the friction angle in degrees as its scenario key has it.
struct SoilPresetRow {
  SoilType type;
  const char* doc;
  double cohesion_pa, friction_angle_deg, shear_modulus_m, friction_coefficient, rolling_resistance,
      draft_factor;
};

// Wet grass is calibrated to the paper's field, the only measurement of it there is: the MHE's
// kappa stayed close to 1 (Sec. 6), "a very low influence of slip". With K = 1.5 cm and mu_s = 0.30
// this tractor pulling the weeder slipped 17 % on average (kappa_mean 0.83) and its slip ran away
// whenever the controller asked for more wheel speed. A grass sward binds the top soil with its
// roots, so the thrust builds over a short shear displacement: K = 0.6 cm (the firm end of Wong's
// range) and mu_s = 0.35 (the top of the wet-grass range) give kappa_mean 0.955 and mu_mean 0.95 in
// the paper scenario (seed 1, true state fed back). Dry grass is firmer than the wet sward.
// clang-format off
constexpr SoilPresetRow kPresets[kSoilTypes] = {
  //  type                doc                                c [Pa]  phi [deg]  K [m]  mu_s  rr     draft
  {SoilType::kDryGrass, "dry grass",                         4.0e3,  30.0,      0.005, 0.55, 0.04,  1.15},
  {SoilType::kWetGrass, "wet grass (the paper's field)",     2.0e3,  18.0,      0.006, 0.35, 0.05,  1.0},
  {SoilType::kMud,      "mud",                               2.0e3,  10.0,      0.016, 0.28, 0.06,  0.7},
  {SoilType::kHard,     "the hard test surface (concrete)",  0.0,    40.0,      0.002, 0.80, 0.015, 1.0},
};
// clang-format on

}  // namespace

SoilParams soilPreset(SoilType t) {
  const SoilPresetRow& r = kPresets[static_cast<int>(t)];
  SoilParams p;
  p.cohesion_pa = r.cohesion_pa;
  p.friction_angle_rad = r.friction_angle_deg * kDeg;
  p.shear_modulus_m = r.shear_modulus_m;
  p.friction_coefficient = r.friction_coefficient;
  p.rolling_resistance = r.rolling_resistance;
  p.draft_factor = r.draft_factor;
  return p;
}

SoilTable defaultSoilTable() {
  SoilTable table;
  for (int i = 0; i < kSoilTypes; ++i) table[i] = soilPreset(static_cast<SoilType>(i));
  return table;
}

namespace {

std::string soilKey(const std::string& soil, const char* param) {
  return "soils." + soil + "." + param;
}

SoilComponent soilComponent(const SoilPresetRow& r) {
  using namespace keys;
  const std::string n = soilName(r.type);
  SoilComponent c;
  c.name = n;
  c.description = r.doc;
  // clang-format off
  c.keys = {
    real(soilKey(n, "cohesion_pa"), "Pa", r.cohesion_pa, closed(0, 1e6), n + ": cohesion c of the soil-shear model"),
    real(soilKey(n, "friction_angle_deg"), "deg", r.friction_angle_deg, closed(0, 89), n + ": internal friction angle phi"),
    real(soilKey(n, "shear_modulus_m"), "m", r.shear_modulus_m, aboveUpTo(0, 1), n + ": shear deformation modulus K (Janosi-Hanamoto)"),
    real(soilKey(n, "friction_coefficient"), "", r.friction_coefficient, aboveUpTo(0, 3), n + ": cap mu_s of the shear force per normal load"),
    real(soilKey(n, "rolling_resistance"), "", r.rolling_resistance, closed(0, 1), n + ": rolling-resistance coefficient, force per load"),
    real(soilKey(n, "draft_factor"), "", r.draft_factor, closed(0, 10), n + ": implement draft relative to wet grass"),
  };
  // clang-format on
  c.make = [n](const ScenarioReader& sc) {
    SoilParams p;
    p.cohesion_pa = sc.getDouble(soilKey(n, "cohesion_pa"));
    p.friction_angle_rad = sc.getDouble(soilKey(n, "friction_angle_deg")) * kDeg;
    p.shear_modulus_m = sc.getDouble(soilKey(n, "shear_modulus_m"));
    p.friction_coefficient = sc.getDouble(soilKey(n, "friction_coefficient"));
    p.rolling_resistance = sc.getDouble(soilKey(n, "rolling_resistance"));
    p.draft_factor = sc.getDouble(soilKey(n, "draft_factor"));
    return p;
  };
  return c;
}

}  // namespace

SoilRegistry& soilRegistry() {
  static SoilRegistry registry = [] {
    SoilRegistry r("soil");
    for (const SoilPresetRow& row : kPresets) r.add(soilComponent(row));
    return r;
  }();
  return registry;
}

SoilTable soilTableFrom(const ScenarioReader& sc) {
  if (soilRegistry().entries().size() != static_cast<std::size_t>(kSoilTypes)) {
    throw std::logic_error("soil registry: the terrain's soil map holds the " +
                           std::to_string(kSoilTypes) + " SoilType values; a soil is added there");
  }
  SoilTable table;
  for (int i = 0; i < kSoilTypes; ++i) table[i] = soilRegistry().entries()[i].make(sc);
  return table;
}

}  // namespace ft
