#include "controller/path_tracker.h"

#include <algorithm>
#include <cmath>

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
  const double s_ref = target.s_m;
  c.u1_mps = std::clamp((v_ref + o_.progress_gain_1ps * (s_ref - here.s_m)) / kappa, 0.0,
                        o_.speed_max_mps);
  if (!std::isfinite(c.u1_mps) || !std::isfinite(c.u2_radps)) c = Command{0.0, 0.0, true};
  health_.plan_max_abs_delta_rad = std::abs(delta_des);
  health_.plan_max_abs_u2_radps = std::abs(c.u2_radps);
  return c;
}

}  // namespace ft
