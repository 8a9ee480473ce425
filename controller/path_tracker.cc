#include "controller/path_tracker.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "controller/progress_speed.h"
#include "engine/angles.h"

namespace ft {

PathTracker::PathTracker(const PathTrackerOptions& options, const Reference& reference,
                         bool fixed_params)
    : o_(options), reference_(reference), fixed_params_(fixed_params) {}

std::string PathTracker::name() const {
  return o_.law == PathTrackerOptions::Law::kPurePursuit ? "pure_pursuit" : "stanley";
}

Command PathTracker::feedback(const Estimate& e, double t_s) {
  const double kappa = fixed_params_ ? 1.0 : std::max(e.p(Ix::p_kappa), 0.05);
  const double mu = fixed_params_ ? 1.0 : std::max(e.p(Ix::p_mu), 0.05);
  const Eigen::Vector2d p(e.x(Ix::x), e.x(Ix::y));
  const double beta = e.x(Ix::beta), delta = e.x(Ix::delta);
  const double l = o_.wheelbase_m;

  const Projection here = reference_.project(p, s_progress_m_, o_.search_window_m);
  s_progress_m_ = here.s_m;
  const ReferencePoint target = reference_.at(t_s);
  const double v_ref = target.speed_mps;
  const double v = std::max(0.0, kappa * e.u1_hat_mps);

  double delta_des = 0.0;
  if (o_.law == PathTrackerOptions::Law::kPurePursuit) {
    const double Ld = o_.lookahead_m + o_.lookahead_gain_s * std::max(v, v_ref);
    const ReferencePoint goal = reference_.atS(here.s_m + Ld);
    const Eigen::Vector2d d(goal.x_m - p.x(), goal.y_m - p.y());
    const double alpha = wrapPi(std::atan2(d.y(), d.x()) - beta);
    const double curvature = 2.0 * std::sin(alpha) / std::max(d.norm(), 0.1);
    delta_des = std::atan(l * curvature) / mu;
  } else {
    const Eigen::Vector2d front = p + l * Eigen::Vector2d(std::cos(beta), std::sin(beta));
    const Projection fp = reference_.project(front, here.s_m + l, o_.search_window_m);
    const double psi_e = wrapPi(fp.point.heading_rad - beta);
    const double cross = fp.lateral_m;  // + = front axle left of the path: steer right
    delta_des = (psi_e + std::atan2(-o_.stanley_gain * cross, v + o_.stanley_soft_mps)) / mu;
  }
  delta_des = std::clamp(delta_des, -o_.steer_angle_max_rad, o_.steer_angle_max_rad);

  Command c;
  c.u2_radps = std::clamp(o_.steer_gain_1ps * (delta_des - delta), -o_.steer_rate_max_radps,
                          o_.steer_rate_max_radps);
  c.u1_mps =
      progressSpeedCommand(target, here.s_m, kappa, o_.progress_gain_1ps, o_.speed_max_mps);
  if (!std::isfinite(c.u1_mps) || !std::isfinite(c.u2_radps)) c = Command{0.0, 0.0, true};
  health_.plan_max_abs_delta_rad = std::abs(delta_des);
  health_.plan_max_abs_u2_radps = std::abs(c.u2_radps);
  return c;
}

PathTrackerOptions pathTrackerOptionsFrom(const ScenarioReader& sc, PathTrackerOptions::Law law) {
  PathTrackerOptions o;
  o.law = law;
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
  o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
  o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.steer_gain_1ps = sc.getDouble("tracker.steer_gain_1ps");
  o.progress_gain_1ps = sc.getDouble("tracker.progress_gain_1ps");
  o.lookahead_m = sc.getDouble("tracker.lookahead_m");
  o.lookahead_gain_s = sc.getDouble("tracker.lookahead_gain_s");
  o.stanley_gain = sc.getDouble("tracker.stanley_gain");
  o.stanley_soft_mps = sc.getDouble("tracker.stanley_soft_mps");
  return o;
}

namespace {

using namespace keys;

/// The loop gains both baselines share.
std::vector<KeySpec> trackerLoopKeys() {
  // clang-format off
  return {
    real("tracker.steer_gain_1ps", "1/s", 5.0, closed(0.1, 100), "pure pursuit and Stanley: gain of the steering-rate loop on the steering-angle error"),
    real("tracker.progress_gain_1ps", "1/s", 0.5, closed(0, 10), "pure pursuit and Stanley: gain of the wheel speed on the along-track lag behind the time-based reference"),
  };
  // clang-format on
}

ControllerComponent trackerComponent(PathTrackerOptions::Law law, std::string name,
                                     std::string description, std::vector<KeySpec> law_keys) {
  ControllerComponent c;
  c.name = std::move(name);
  c.description = std::move(description);
  c.keys = trackerLoopKeys();
  for (const KeySpec& k : trackerLoopKeys()) c.tunable_keys.push_back(k.name);
  for (KeySpec& k : law_keys) {
    c.tunable_keys.push_back(k.name);
    c.keys.push_back(std::move(k));
  }
  c.make = [law](const ScenarioReader& sc,
                 const ControllerContext& ctx) -> std::unique_ptr<Controller> {
    return std::make_unique<PathTracker>(pathTrackerOptionsFrom(sc, law), ctx.reference,
                                         ctx.fixed_params);
  };
  return c;
}

}  // namespace

ControllerComponent purePursuitComponent() {
  // clang-format off
  return trackerComponent(PathTrackerOptions::Law::kPurePursuit, "pure_pursuit",
      "pure pursuit (Coulter 1992) on the rear axle, the geometric baseline", {
    real("tracker.lookahead_m", "m", 1.5, closed(0.1, 20), "pure pursuit: lookahead distance at standstill"),
    real("tracker.lookahead_gain_s", "s", 0.5, closed(0, 10), "pure pursuit: lookahead growth with speed"),
  });
  // clang-format on
}

ControllerComponent stanleyComponent() {
  // clang-format off
  return trackerComponent(PathTrackerOptions::Law::kStanley, "stanley",
      "Stanley (Hoffmann et al. 2007) on the front axle, the second geometric baseline", {
    real("tracker.stanley_gain", "1/s", 1.5, closed(0, 50), "Stanley: gain on the front axle's cross-track error"),
    real("tracker.stanley_soft_mps", "m/s", 0.5, closed(0.01, 10), "Stanley: softening speed of the cross-track term"),
  });
  // clang-format on
}

}  // namespace ft
