// A test plug-in: a controller `test_hold` that drives straight at a speed of its own key
// (test_hold.speed_mps) and holds the steering at zero. Built twice: as itself, and with
// FIELDTRACK_PLUGIN_BUILT_AGAINST set to a version no fieldtrack has, to be refused.

#include <memory>

#include "experiments/plugin.h"

namespace {

class HoldController final : public ft::Controller {
 public:
  explicit HoldController(double speed_mps) : speed_mps_(speed_mps) {}
  std::string name() const override { return "test_hold"; }
  ft::Command feedback(const ft::Estimate& e, double) override {
    return ft::Command{speed_mps_, -2.0 * e.x(ft::Ix::delta), false};
  }
  void prepare(double) override {}

 private:
  double speed_mps_;
};

void registerHold(ft::PluginHost& host) {
  ft::ControllerComponent c;
  c.name = "test_hold";
  c.description = "test plug-in: straight ahead at test_hold.speed_mps";
  c.keys = {ft::keys::real("test_hold.speed_mps", "m/s", 0.7, ft::keys::closed(0, 3),
                           "speed of the test plug-in's controller")};
  c.make = [](const ft::ScenarioReader& sc,
              const ft::ControllerContext&) -> std::unique_ptr<ft::Controller> {
    return std::make_unique<HoldController>(sc.getDouble("test_hold.speed_mps"));
  };
  host.addController(std::move(c));
}

}  // namespace

FIELDTRACK_PLUGIN(registerHold)
