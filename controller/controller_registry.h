#pragma once
// The registry of controllers (engine/component_registry.h): `--set controller=NAME` picks one.
// The built-ins are listed in controller_registry.cc, one line each; each one's keys, options
// converter and factory live beside it (nmpcComponent() in nmpc_controller.cc, ...).

#include <functional>
#include <memory>

#include "controller/reference.h"
#include "engine/component_registry.h"
#include "engine/interfaces.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// What the loop hands a controller's factory besides the scenario.
struct ControllerContext {
  const KinematicModel& model;  ///< the paper's model with the scenario's l and d
  const Reference& reference;   ///< outlives the controller
  bool fixed_params = false;    ///< kappa = mu = 1 whatever the estimate says (the ablation)
};

using ControllerFactory =
    std::function<std::unique_ptr<Controller>(const ScenarioReader&, const ControllerContext&)>;
using ControllerComponent = Component<ControllerFactory>;
using ControllerRegistry = ComponentRegistry<ControllerFactory>;

/// Every controller: the built-ins first, then those plug-ins added.
ControllerRegistry& controllerRegistry();

}  // namespace ft
