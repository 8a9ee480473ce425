#pragma once
// The registry of plants (engine/component_registry.h): `--set plant=NAME` picks one. Built-ins:
// `kinematic` (the paper's model, Eq. 1) and `bullet` (the rigid-body tractor on its own seeded
// terrain), with their keys and option converters in plant_registry.cc.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>

#include "engine/component_registry.h"
#include "engine/interfaces.h"

namespace ft {

struct KinematicPlantOptions;
struct TractorOptions;
struct TerrainOptions;

/// What the loop hands a plant's factory besides the scenario.
struct PlantContext {
  StateVec x0 = StateVec::Zero();  ///< start pose (rear-axle centre, heading, steering angle)
  std::uint64_t seed = 0;          ///< the run seed; streams are derived from it by name
  /// Bounding box of the reference in W [m]: a field is laid out to cover it.
  Eigen::Vector2d reference_min_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d reference_max_m = Eigen::Vector2d::Zero();
};

using PlantFactory =
    std::function<std::unique_ptr<Plant>(const ScenarioReader&, const PlantContext&)>;
using PlantComponent = Component<PlantFactory>;
using PlantRegistry = ComponentRegistry<PlantFactory>;

/// Every plant: the built-ins first, then those plug-ins added.
PlantRegistry& plantRegistry();

/// Options of the built-in plants from the scenario.
KinematicPlantOptions kinematicPlantOptionsFrom(const ScenarioReader& sc);
TractorOptions tractorOptionsFrom(const ScenarioReader& sc);
/// The field under the reference's bounding box plus margins, centred on it (the Bullet origin),
/// with the soils' parameters from their keys (soils.*).
TerrainOptions terrainOptionsFrom(const ScenarioReader& sc, const Eigen::Vector2d& reference_min_m,
                                  const Eigen::Vector2d& reference_max_m);

}  // namespace ft
