#pragma once
// Soils of the field (docs/design.md, section 8): the parameters of the Janosi–Hanamoto soil-shear
// traction model, rolling resistance and the implement's draft, per soil type, with presets from
// the terramechanics and agricultural-machinery literature (sources in soil.cc). SI units.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>

#include "engine/component_registry.h"

namespace ft {

/// Soil of one patch. The scenario key `soil` names the base soil: dry, wet (default), mud, hard.
enum class SoilType : std::uint8_t { kDryGrass = 0, kWetGrass = 1, kMud = 2, kHard = 3 };
inline constexpr int kSoilTypes = 4;

/// Scenario name of a soil type: "dry", "wet", "mud", "hard".
const char* soilName(SoilType t);
/// The soil type of a scenario name; nullopt for an unknown name.
std::optional<SoilType> soilFromName(std::string_view name);

/// Parameters of one soil for the tire–soil model and the implement.
///   shear force  F = F_max (1 - K/(s L) (1 - exp(-s L / K)))   (Janosi & Hanamoto 1961)
///   F_max        = min(A c + W tan(phi), mu_s W)
struct SoilParams {
  double cohesion_pa = 0.0;           ///< c [Pa], >= 0
  double friction_angle_rad = 0.0;    ///< phi [rad], in [0, pi/2)
  double shear_modulus_m = 0.01;      ///< K, shear deformation modulus [m], > 0
  double friction_coefficient = 0.5;  ///< mu_s, cap of the shear force per normal load [-], > 0
  double rolling_resistance = 0.05;   ///< rolling-resistance coefficient, force / load [-], >= 0
  double draft_factor = 1.0;          ///< implement draft relative to wet grass [-], >= 0
};

/// The preset of a soil type (values and sources in soil.cc).
SoilParams soilPreset(SoilType t);

/// Parameters of every soil type, indexed by SoilType; the presets unless a scenario overrides.
using SoilTable = std::array<SoilParams, kSoilTypes>;
SoilTable defaultSoilTable();

/// The registry of soils: each soil's parameters are scenario keys soils.<name>.<parameter>,
/// defaulting to its preset, so a user models their own field without recompiling. The registry
/// holds the built-in soil types in SoilType order and is closed: the terrain's soil map stores a
/// SoilType, so a new soil is a new SoilType with its row in soil.cc's preset table (plug-ins
/// register no soils).
using SoilFactory = std::function<SoilParams(const ScenarioReader&)>;
using SoilComponent = Component<SoilFactory>;
using SoilRegistry = ComponentRegistry<SoilFactory>;
SoilRegistry& soilRegistry();

/// Every soil's parameters from its keys (soils.*), indexed by SoilType.
SoilTable soilTableFrom(const ScenarioReader& sc);

}  // namespace ft
