#pragma once
// The registry of estimators (engine/component_registry.h): `--set estimator=NAME` picks one. The
// built-ins are listed in estimator_registry.cc; each one's keys, options converter and factory
// live beside it (mheComponent() in mhe_estimator.cc, ...).

#include <functional>
#include <memory>

#include "engine/component_registry.h"
#include "engine/interfaces.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// What the loop hands an estimator's factory besides the scenario.
struct EstimatorContext {
  const KinematicModel& model;  ///< the paper's model with the scenario's l and d
  /// The plant's ground truth: only the `truth` estimator reads it.
  const TruthSource& truth;
  bool fixed_params = false;  ///< kappa = mu = 1 fixed (the no-adaptation ablation)
};

using EstimatorFactory =
    std::function<std::unique_ptr<Estimator>(const ScenarioReader&, const EstimatorContext&)>;
using EstimatorComponent = Component<EstimatorFactory>;
using EstimatorRegistry = ComponentRegistry<EstimatorFactory>;

/// Every estimator: the built-ins first, then those plug-ins added.
EstimatorRegistry& estimatorRegistry();

}  // namespace ft
