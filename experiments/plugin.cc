#include "experiments/plugin.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "experiments/scenario.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

/// Registers a plug-in's components under its name, and lists them.
class Host final : public PluginHost {
 public:
  Host(std::string origin, LoadedPlugin& record) : origin_(std::move(origin)), record_(record) {}

  void addPlant(PlantComponent c) override { add(plantRegistry(), std::move(c)); }
  void addEstimator(EstimatorComponent c) override { add(estimatorRegistry(), std::move(c)); }
  void addController(ControllerComponent c) override { add(controllerRegistry(), std::move(c)); }
  void addReference(ReferenceComponent c) override { add(referenceRegistry(), std::move(c)); }

 private:
  template <class Registry, class Entry>
  void add(Registry& registry, Entry c) {
    c.origin = origin_;
    record_.components.push_back(registry.kind() + " " + c.name);
    registry.add(std::move(c));
  }

  std::string origin_;
  LoadedPlugin& record_;
};

std::deque<LoadedPlugin>& plugins() {
  static std::deque<LoadedPlugin> loaded;
  return loaded;
}

void removeComponentsOf(const std::string& origin) {
  plantRegistry().removeOrigin(origin);
  estimatorRegistry().removeOrigin(origin);
  controllerRegistry().removeOrigin(origin);
  referenceRegistry().removeOrigin(origin);
}

template <class Fn>
Fn symbol(void* handle, const char* name, const std::string& path) {
  void* p = dlsym(handle, name);
  if (p == nullptr) {
    throw PluginError("plug-in " + path + ": not a fieldtrack plug-in (it defines no " + name +
                      "; end its source with FIELDTRACK_PLUGIN(...))");
  }
  return reinterpret_cast<Fn>(p);
}

}  // namespace

const std::deque<LoadedPlugin>& loadedPlugins() { return plugins(); }

const LoadedPlugin& loadPlugin(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw PluginError("plug-in " + path + ": no such file");
  const std::string absolute = fs::canonical(path, ec).string();
  for (const LoadedPlugin& p : plugins()) {
    if (p.path == absolute) return p;
  }
  void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw PluginError("plug-in " + path + ": cannot be loaded: " + (why ? why : "unknown error"));
  }
  // Never dlclose: the registered factories' code lives in the library.
  using VersionFn = const char* (*)();
  using AbiFn = int (*)();
  using RegisterFn = void (*)(PluginHost&);
  const auto version = symbol<VersionFn>(handle, "fieldtrack_plugin_version", path);
  const auto abi = symbol<AbiFn>(handle, "fieldtrack_plugin_abi", path);
  const auto register_fn = symbol<RegisterFn>(handle, "fieldtrack_plugin_register", path);
  LoadedPlugin record{absolute, version(), {}};
  if (record.built_against != kVersion || abi() != kPluginAbi) {
    throw PluginError("plug-in " + path + " was built against fieldtrack " + record.built_against +
                      " (plug-in ABI " + std::to_string(abi()) + "), this is fieldtrack " +
                      kVersion + " (plug-in ABI " + std::to_string(kPluginAbi) +
                      "); rebuild it against this version");
  }
  Host host(absolute, record);
  try {
    register_fn(host);
    scenarioKeys();  // rebuilds and checks the key table with the plug-in's keys
  } catch (const std::exception& e) {
    removeComponentsOf(absolute);
    throw PluginError("plug-in " + path + ": its registration failed: " + e.what());
  }
  plugins().push_back(std::move(record));
  return plugins().back();
}

}  // namespace ft
