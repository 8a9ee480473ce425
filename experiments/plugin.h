#pragma once
// Run-time plug-ins: a shared library built against an installed fieldtrack (find_package, target
// fieldtrack::plugin) that registers its own plants, estimators, controllers or references, loaded
// with `fieldtrack run|batch|keys|tune|bench|components --plugin FILE`. A plug-in declares its
// scenario keys like any built-in component; they appear in `fieldtrack keys` and in every
// resolved scenario.yaml once it is loaded.
//
// A plug-in is one source file that ends with
//
//   void registerMine(ft::PluginHost& host) { host.addController(mineComponent()); }
//   FIELDTRACK_PLUGIN(registerMine)
//
// The host refuses a plug-in built against another fieldtrack version, naming both, and a file
// that is missing, not a shared library, or not a plug-in, with one line each. Symbols the
// plug-in uses (Reference, the key builders, ...) are resolved against the fieldtrack executable
// that loads it, so it links no fieldtrack library of its own.

#include <deque>
#include <string>
#include <vector>

#include "controller/controller_registry.h"
#include "controller/reference_registry.h"
#include "estimator/estimator_registry.h"
#include "fieldtrack/version.h"
#include "vehicle/plant_registry.h"

namespace ft {

/// Bumped when PluginHost or the component types change shape.
inline constexpr int kPluginAbi = 1;

/// What a plug-in's registration function is handed: the host's registries.
class PluginHost {
 public:
  virtual ~PluginHost() = default;
  virtual void addPlant(PlantComponent c) = 0;
  virtual void addEstimator(EstimatorComponent c) = 0;
  virtual void addController(ControllerComponent c) = 0;
  virtual void addReference(ReferenceComponent c) = 0;
};

/// A plug-in that cannot be loaded; what() is one line naming the file and why.
struct PluginError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// One loaded plug-in.
struct LoadedPlugin {
  std::string path;                     ///< absolute
  std::string built_against;            ///< the fieldtrack version it was built against
  std::vector<std::string> components;  ///< "controller carrot", ...
};

/// Loads the plug-in at `path` and registers its components (a second load of the same file is a
/// no-op). Call before any Scenario is made. All or nothing: when its registration throws, a name
/// is taken, or its keys break the key table (a key declared unlike the built-in of that name, a
/// bad unit or doc), every component it added is removed again and PluginError names the file and
/// the reason. The reference stays valid.
const LoadedPlugin& loadPlugin(const std::string& path);

/// The plug-ins loaded so far, in load order.
const std::deque<LoadedPlugin>& loadedPlugins();

}  // namespace ft

/// The version a plug-in declares; only a test overrides it, to be refused.
#ifndef FIELDTRACK_PLUGIN_BUILT_AGAINST
#define FIELDTRACK_PLUGIN_BUILT_AGAINST ::ft::kVersion
#endif

/// Defines the entry points of a plug-in whose registration function is `register_function`,
/// a `void(ft::PluginHost&)`.
#define FIELDTRACK_PLUGIN(register_function)                                                  \
  extern "C" __attribute__((visibility("default"))) const char* fieldtrack_plugin_version() { \
    return FIELDTRACK_PLUGIN_BUILT_AGAINST;                                                   \
  }                                                                                           \
  extern "C" __attribute__((visibility("default"))) int fieldtrack_plugin_abi() {             \
    return ::ft::kPluginAbi;                                                                  \
  }                                                                                           \
  extern "C" __attribute__((visibility("default"))) void fieldtrack_plugin_register(          \
      ::ft::PluginHost& host) {                                                               \
    register_function(host);                                                                  \
  }
