// A test plug-in whose registration breaks the key table: a controller `test_bad` that declares
// nmpc.horizon unlike the NMPC does. Loading it must fail whole, naming the file.

#include <memory>

#include "experiments/plugin.h"

namespace {

void registerBad(ft::PluginHost& host) {
  ft::ControllerComponent c;
  c.name = "test_bad";
  c.description = "test plug-in: a key that clashes with a built-in's";
  c.keys = {ft::keys::integer("nmpc.horizon", 3, ft::keys::closed(1, 5), "a clashing key")};
  c.make = [](const ft::ScenarioReader&,
              const ft::ControllerContext&) -> std::unique_ptr<ft::Controller> { return nullptr; };
  host.addController(std::move(c));
}

}  // namespace

FIELDTRACK_PLUGIN(registerBad)
