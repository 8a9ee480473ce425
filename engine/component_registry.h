#pragma once
// The registry of one kind of component (plants, estimators, controllers, references, soils):
// each entry is a name, a one-line description, the scenario keys it owns and a factory. The
// scenario's key table, the choices of the `plant`, `estimator` and `controller` keys, `fieldtrack
// keys`, `fieldtrack components`, `fieldtrack tune` and the phase names of summary.json and bench
// are all read from the registries, so a component added in one place is known everywhere.
//
// Built-in components are listed in one registration file per kind (e.g.
// controller/controller_registry.cc); a plug-in adds its own through experiments/plugin.h before
// any scenario is built.

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/scenario_key.h"

namespace ft {

/// One registered component. `Factory` is the kind's factory type (a std::function).
template <class Factory>
struct Component {
  std::string name;         ///< the value that selects it, e.g. `--set controller=lqr`
  std::string description;  ///< one line, for `fieldtrack components`
  /// The scenario keys it owns. Two components may declare the same key only with the same spec
  /// (pure pursuit and Stanley share their loop gains).
  std::vector<KeySpec> keys;
  Factory make;
  /// Keys `fieldtrack tune` searches over (controllers; empty = nothing to tune).
  std::vector<std::string> tunable_keys;
  /// "built-in", or the plug-in file that registered it.
  std::string origin = "built-in";
};

/// Counts every registration of every kind, so that the scenario's key table knows when to rebuild
/// itself (a plug-in registers after the built-ins were read).
std::uint64_t& componentGeneration();

/// The components of one kind, in registration order.
template <class Factory>
class ComponentRegistry {
 public:
  using Entry = Component<Factory>;

  explicit ComponentRegistry(std::string kind) : kind_(std::move(kind)) {}

  /// Adds a component; a name already taken is a std::logic_error naming both origins.
  void add(Entry entry) {
    if (entry.name.empty()) throw std::logic_error(kind_ + " registry: a component needs a name");
    if (const Entry* old = find(entry.name)) {
      throw std::logic_error(kind_ + " '" + entry.name + "' is registered twice (" + old->origin +
                             " and " + entry.origin + ")");
    }
    entries_.push_back(std::move(entry));
    ++componentGeneration();
  }

  /// Removes every component registered from `origin` (a plug-in whose registration failed).
  void removeOrigin(const std::string& origin) {
    const auto end = std::remove_if(entries_.begin(), entries_.end(),
                                    [&](const Entry& e) { return e.origin == origin; });
    if (end == entries_.end()) return;
    entries_.erase(end, entries_.end());
    ++componentGeneration();
  }

  /// The component called `name`, or nullptr.
  const Entry* find(std::string_view name) const {
    const auto it = std::find_if(entries_.begin(), entries_.end(),
                                 [&](const Entry& e) { return e.name == name; });
    return it == entries_.end() ? nullptr : &*it;
  }

  /// The component called `name`; an unknown name is a ScenarioError naming `key` and the choices.
  const Entry& get(std::string_view name, const std::string& key) const {
    if (const Entry* e = find(name)) return *e;
    std::string list;
    for (const Entry& e : entries_) list += (list.empty() ? "" : ", ") + e.name;
    throw ScenarioError("scenario", key,
                        "no " + kind_ + " called '" + std::string(name) + "' is registered (" +
                            list + "); a plug-in's component needs --plugin FILE");
  }

  const std::vector<Entry>& entries() const { return entries_; }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.push_back(e.name);
    return out;
  }

  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
};

}  // namespace ft
