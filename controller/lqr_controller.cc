#include "controller/lqr_controller.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "controller/progress_speed.h"
#include "engine/angles.h"

namespace ft {
LqrDesign designLqr(const LqrOptions& o, double v_mps, double mu, double delta_ff_rad,
                    const Eigen::Matrix3d& warm) {
  const double v = std::max(v_mps, o.min_design_speed_mps);
  const double c = std::cos(mu * delta_ff_rad);
  const double g = v * mu / (o.wheelbase_m * c * c);
  const double T = o.sample_period_s;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  A(0, 1) = v;
  A(1, 2) = g;
  const Eigen::Matrix3d A2 = A * A;
  const Eigen::Vector3d B(0.0, 0.0, 1.0);
  LqrDesign d;
  d.A_d = Eigen::Matrix3d::Identity() + A * T + A2 * (T * T / 2.0);
  d.B_d = (Eigen::Matrix3d::Identity() * T + A * (T * T / 2.0) + A2 * (T * T * T / 6.0)) * B;

  const Eigen::Matrix3d Q =
      Eigen::Vector3d(o.weight_lateral_1pm2, o.weight_heading_1prad2, o.weight_steer_1prad2)
          .asDiagonal();
  const double r = o.weight_steer_rate_s2prad2;
  Eigen::Matrix3d P = warm.isZero() ? Q : warm;
  for (d.iterations = 1; d.iterations <= o.riccati_iterations_max; ++d.iterations) {
    const Eigen::Vector3d PB = P * d.B_d;
    const double s = r + d.B_d.dot(PB);
    const Eigen::RowVector3d K = (PB.transpose() * d.A_d) / s;
    const Eigen::Matrix3d next =
        Q + d.A_d.transpose() * P * d.A_d - d.A_d.transpose() * PB * (PB.transpose() * d.A_d) / s;
    const double change = (next - P).norm();
    P = next;
    d.K = K;
    if (change <= o.riccati_tolerance * P.norm()) {
      d.converged = true;
      break;
    }
  }
  d.iterations = std::min(d.iterations, o.riccati_iterations_max);
  const Eigen::Vector3d PB = P * d.B_d;
  d.K = (PB.transpose() * d.A_d) / (r + d.B_d.dot(PB));
  d.P = P;
  return d;
}

LqrController::LqrController(const LqrOptions& options, const Reference& reference,
                             bool fixed_params)
    : o_(options), reference_(reference), fixed_params_(fixed_params) {}

Command LqrController::feedback(const Estimate& e, double t_s) {
  const double kappa = fixed_params_ ? 1.0 : std::max(e.p(Ix::p_kappa), 0.05);
  const double mu = fixed_params_ ? 1.0 : std::max(e.p(Ix::p_mu), 0.05);
  const Eigen::Vector2d p(e.x(Ix::x), e.x(Ix::y));
  const Projection here = reference_.project(p, s_progress_m_, o_.search_window_m);
  s_progress_m_ = here.s_m;
  const ReferencePoint target = reference_.at(t_s);

  const double delta_ff = std::atan(o_.wheelbase_m * here.point.curvature_1pm) / mu;
  const double v = std::max(target.speed_mps, kappa * e.u1_hat_mps);
  const LqrDesign d = designLqr(o_, v, mu, delta_ff, P_);
  P_ = d.P;
  const Eigen::Vector3d xi(here.lateral_m, wrapPi(e.x(Ix::beta) - here.point.heading_rad),
                           e.x(Ix::delta) - delta_ff);

  // The rate bound, and no further than the angle bound within one sample period.
  const double delta = e.x(Ix::delta), T = o_.sample_period_s;
  const double up = std::clamp((o_.steer_angle_max_rad - delta) / T, 0.0, o_.steer_rate_max_radps);
  const double down =
      std::clamp((-o_.steer_angle_max_rad - delta) / T, -o_.steer_rate_max_radps, 0.0);
  Command c;
  c.u2_radps = std::clamp(-d.K.dot(xi), down, up);
  c.u1_mps = progressSpeedCommand(target, here.s_m, kappa, o_.progress_gain_1ps, o_.speed_max_mps);
  if (!std::isfinite(c.u1_mps) || !std::isfinite(c.u2_radps)) c = Command{0.0, 0.0, true};
  health_.plan_max_abs_delta_rad = std::abs(delta_ff);
  health_.plan_max_abs_u2_radps = std::abs(c.u2_radps);
  health_.qp_iterations = d.iterations;
  return c;
}

LqrOptions lqrOptionsFrom(const ScenarioReader& sc) {
  LqrOptions o;
  o.wheelbase_m = sc.getDouble("vehicle.wheelbase_m");
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
  o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
  o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
  o.weight_lateral_1pm2 = sc.getDouble("lqr.weight_lateral");
  o.weight_heading_1prad2 = sc.getDouble("lqr.weight_heading");
  o.weight_steer_1prad2 = sc.getDouble("lqr.weight_steer");
  o.weight_steer_rate_s2prad2 = sc.getDouble("lqr.weight_steer_rate");
  o.progress_gain_1ps = sc.getDouble("lqr.progress_gain_1ps");
  return o;
}

ControllerComponent lqrComponent() {
  using namespace keys;
  ControllerComponent c;
  c.name = "lqr";
  c.description = "LQR on the linearized path-error model (lateral, heading, steering angle)";
  // clang-format off
  c.keys = {
    real("lqr.weight_lateral", "1/m^2", 1.0, closed(0, 1e6), "LQR: weight q_e on the lateral offset from the path"),
    real("lqr.weight_heading", "1/rad^2", 1.0, closed(0, 1e6), "LQR: weight q_psi on the heading error"),
    real("lqr.weight_steer", "1/rad^2", 0.1, closed(0, 1e6), "LQR: weight q_delta on the steering angle's deviation from the curvature feedforward"),
    real("lqr.weight_steer_rate", "s^2/rad^2", 1.0, aboveUpTo(0, 1e6), "LQR: weight r on the steering rate"),
    real("lqr.progress_gain_1ps", "1/s", 0.5, closed(0, 10), "LQR: gain of the wheel speed on the along-track lag behind the time-based reference"),
  };
  // clang-format on
  for (const KeySpec& k : c.keys) c.tunable_keys.push_back(k.name);
  c.make = [](const ScenarioReader& sc,
              const ControllerContext& ctx) -> std::unique_ptr<Controller> {
    return std::make_unique<LqrController>(lqrOptionsFrom(sc), ctx.reference, ctx.fixed_params);
  };
  return c;
}

}  // namespace ft
