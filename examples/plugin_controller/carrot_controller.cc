// Follow the carrot, as a fieldtrack plug-in: the tractor steers its heading towards a point (the
// carrot) a fixed distance ahead of its nearest point on the path,
//   delta_des = k (bearing to the carrot - heading),   u2 = k_delta (delta_des - delta_hat),
// through the same steering-rate actuator and bounds as the built-in controllers, with the wheel
// speed tracking the time-based reference's progress, u1 = (v_ref + k_s (s_ref - s)) / kappa_hat.
// Its keys (carrot.*) are declared here, so `fieldtrack keys --plugin libcarrot.so` lists them.

#include <algorithm>
#include <cmath>
#include <memory>

#include "controller/progress_speed.h"
#include "experiments/plugin.h"

namespace {

struct CarrotOptions {
  double distance_m = 3.0;            ///< carrot distance ahead of the nearest point [m]
  double heading_gain = 1.0;          ///< k: steering angle per bearing error [-]
  double steer_gain_1ps = 5.0;        ///< k_delta of the steering-rate loop [1/s]
  double progress_gain_1ps = 0.5;     ///< k_s of the along-track loop [1/s]
  double steer_rate_max_radps = 0.6;  ///< |u2| bound [rad/s]
  double steer_angle_max_rad = 0.6;   ///< |delta| bound [rad]
  double speed_max_mps = 2.0;         ///< u1 bound [m/s]
};

class CarrotController final : public ft::Controller {
 public:
  CarrotController(const CarrotOptions& o, const ft::Reference& reference, bool fixed_params)
      : o_(o), reference_(reference), fixed_params_(fixed_params) {}

  std::string name() const override { return "carrot"; }

  ft::Command feedback(const ft::Estimate& e, double t_s) override {
    const double kappa = fixed_params_ ? 1.0 : std::max(e.p(ft::Ix::p_kappa), 0.05);
    const Eigen::Vector2d p(e.x(ft::Ix::x), e.x(ft::Ix::y));
    const ft::Projection here = reference_.project(p, s_m_, 5.0);
    s_m_ = here.s_m;
    const ft::ReferencePoint carrot = reference_.atS(here.s_m + o_.distance_m);
    const double bearing = std::atan2(carrot.y_m - p.y(), carrot.x_m - p.x());
    const double error = std::remainder(bearing - e.x(ft::Ix::beta), 2.0 * M_PI);
    const double delta_des =
        std::clamp(o_.heading_gain * error, -o_.steer_angle_max_rad, o_.steer_angle_max_rad);
    const ft::ReferencePoint target = reference_.at(t_s);
    ft::Command c;
    c.u2_radps = std::clamp(o_.steer_gain_1ps * (delta_des - e.x(ft::Ix::delta)),
                            -o_.steer_rate_max_radps, o_.steer_rate_max_radps);
    c.u1_mps = ft::progressSpeedCommand(target, here.s_m, kappa, o_.progress_gain_1ps,
                                        o_.speed_max_mps);
    return c;
  }

  void prepare(double) override {}

 private:
  CarrotOptions o_;
  const ft::Reference& reference_;
  bool fixed_params_;
  double s_m_ = 0.0;
};

ft::ControllerComponent carrotComponent() {
  using namespace ft::keys;
  ft::ControllerComponent c;
  c.name = "carrot";
  c.description = "follow the carrot: heading towards a point a fixed distance ahead on the path";
  c.keys = {
      real("carrot.distance_m", "m", 3.0, closed(0.5, 20), "carrot distance ahead on the path"),
      real("carrot.heading_gain", "", 1.0, closed(0.05, 10),
           "steering angle per radian of bearing error to the carrot"),
      real("carrot.steer_gain_1ps", "1/s", 5.0, closed(0.1, 100),
           "gain of the steering-rate loop on the steering-angle error"),
      real("carrot.progress_gain_1ps", "1/s", 0.5, closed(0, 10),
           "gain of the wheel speed on the along-track lag"),
  };
  for (const ft::KeySpec& k : c.keys) c.tunable_keys.push_back(k.name);
  c.make = [](const ft::ScenarioReader& sc,
              const ft::ControllerContext& ctx) -> std::unique_ptr<ft::Controller> {
    CarrotOptions o;
    o.distance_m = sc.getDouble("carrot.distance_m");
    o.heading_gain = sc.getDouble("carrot.heading_gain");
    o.steer_gain_1ps = sc.getDouble("carrot.steer_gain_1ps");
    o.progress_gain_1ps = sc.getDouble("carrot.progress_gain_1ps");
    // The bounds every controller shares.
    o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
    o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
    o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
    return std::make_unique<CarrotController>(o, ctx.reference, ctx.fixed_params);
  };
  return c;
}

void registerCarrot(ft::PluginHost& host) { host.addController(carrotComponent()); }

}  // namespace

FIELDTRACK_PLUGIN(registerCarrot)
