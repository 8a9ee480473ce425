#include "controller/controller_registry.h"

#include "controller/lqr_controller.h"
#include "controller/nmpc_controller.h"
#include "controller/path_tracker.h"

namespace ft {

ControllerRegistry& controllerRegistry() {
  static ControllerRegistry registry = [] {
    ControllerRegistry r("controller");
    r.add(nmpcComponent());
    r.add(purePursuitComponent());
    r.add(stanleyComponent());
    r.add(lqrComponent());
    return r;
  }();
  return registry;
}

}  // namespace ft
