#pragma once
// What a run is made of, built from a resolved scenario through the registries: the reference, the
// paper's model, the plant, the estimator and the controller. Nothing here knows a component by
// name; the registries do (engine/component_registry.h).

#include <memory>
#include <string>

#include "controller/reference.h"
#include "engine/interfaces.h"
#include "experiments/scenario.h"
#include "terrain/terrain.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// The parts of one closed loop. The estimator and the controller refer to the plant and the
/// reference, so the bundle is not movable; build it in place.
struct LoopComponents {
  explicit LoopComponents(const Scenario& sc);
  LoopComponents(const LoopComponents&) = delete;
  LoopComponents& operator=(const LoopComponents&) = delete;

  Reference reference;
  KinematicModel model;
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Estimator> estimator;
  std::unique_ptr<Controller> controller;
  /// The registered names, as the scenario selects them (summary.json, phase names).
  std::string plant_name, estimator_name, controller_name;
};

/// The field the Bullet plant lays under `reference` (the video regenerates it from a run's
/// scenario).
TerrainOptions fieldTerrainOptions(const Scenario& sc, const Reference& reference);

}  // namespace ft
