#pragma once
// Controllers and estimators written in Python, registered in the same registries as the built-in
// ones (controller/controller_registry.h, estimator/estimator_registry.h), so that
// `controller=NAME` selects one in a scenario, in fieldtrack.run, in a Simulation and, through
// `python3 -m fieldtrack --import MODULE`, in every child of a batch (docs/design.md, section 11).
//
// A Python component is made by its factory, factory(scenario, context), where scenario is the
// resolved scenario as a dict {key: value} and context a fieldtrack.ComponentContext (the
// reference as NumPy arrays, the wheelbase, the antenna offset, fixed_params). A controller has
// feedback(estimate, t_s) -> Command or (u1_mps, u2_radps) and may have prepare(t_next_s); an
// estimator has estimate(measurement) -> Estimate and may have prepare(command).
//
// The loop runs with the GIL released; each call into Python takes it for the call's duration.
// A Python exception inside the loop leaves it as pybind11::error_already_set and reaches the
// caller as the original exception.

#include <pybind11/pybind11.h>

#include <string>

#include "engine/scenario_key.h"

namespace ft::python {

/// Registers a Python controller; a taken name is a std::logic_error naming both origins.
void registerController(const std::string& name, const std::string& description,
                        pybind11::object factory, const std::string& origin);
/// Registers a Python estimator, likewise.
void registerEstimator(const std::string& name, const std::string& description,
                       pybind11::object factory, const std::string& origin);

/// Registers a C++ controller that commands (u1_mps, u2_radps) at every sample: the baseline of
/// the Python controller's overhead benchmark (examples/python/bench_overhead.py).
void registerConstantController(const std::string& name, double u1_mps, double u2_radps);

/// The resolved scenario as {key: value} (bool, int, float or str by the key's type).
pybind11::dict scenarioDict(const ScenarioReader& sc);

}  // namespace ft::python
