#pragma once
// The registry of references (engine/component_registry.h): `--set reference.kind=NAME` picks
// one. Built-ins: `pattern` (the paper's field pattern) and `file` (a CSV file), with their keys
// and converters in reference_registry.cc.

#include <functional>

#include "controller/reference.h"
#include "engine/component_registry.h"

namespace ft {

using ReferenceFactory = std::function<Reference(const ScenarioReader&)>;
using ReferenceComponent = Component<ReferenceFactory>;
using ReferenceRegistry = ComponentRegistry<ReferenceFactory>;

/// Every reference: the built-ins first, then those plug-ins added.
ReferenceRegistry& referenceRegistry();

/// The reference the scenario selects (reference.kind). A ReferenceError (bad options, a malformed
/// file) becomes a ScenarioError naming the key at fault.
Reference referenceFrom(const ScenarioReader& sc);

}  // namespace ft
