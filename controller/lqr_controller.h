#pragma once
// An LQR on the path-error model: the in-tree example of a controller added through the registry
// (one header/source pair, one registration line in controller_registry.cc). It steers through the
// same steering-rate actuator as the NMPC and the baselines, fed by the same estimator.
//
// Path-error model of the rear axle at its windowed nearest point on the path (heading theta,
// curvature c), with the slip of the paper's model (ground speed v = kappa u1, vehicle curvature
// tan(mu delta) / l):
//   e'     = v sin(psi)                       e: lateral offset, + = left of the path [m]
//   psi'   = v tan(mu delta) / l - v c        psi = beta - theta: heading error [rad]
//   delta' = u2                               u2: steering rate [rad/s]
// Linearized about psi = 0 and the feedforward angle delta_ff = atan(l c) / mu, with
// xi = (e, psi, delta - delta_ff):
//   xi' = A xi + B u2,  A = [0 v 0; 0 0 g; 0 0 0],  g = v mu / (l cos^2(mu delta_ff)),  B = (0,0,1)
// A is nilpotent (A^3 = 0), so the zero-order-hold discretization over Ts is exact in three terms:
//   A_d = I + A Ts + A^2 Ts^2 / 2,   B_d = (I Ts + A Ts^2 / 2 + A^2 Ts^3 / 6) B.
// The gain K minimizes sum(xi' Q xi + r u2^2), Q = diag(q_e, q_psi, q_delta), from the discrete
// algebraic Riccati equation, iterated to convergence at every sample from the last solution (the
// speed and mu change slowly, so a few iterations suffice once warm).
//   u2 = -K xi, clamped to +-u2_max and to what keeps delta within +-delta_max over one period.
// Longitudinal law as the baselines': u1 = (v_ref(t) + k_s (s_ref(t) - s)) / kappa_hat.

#include <Eigen/Core>

#include <string>

#include "controller/controller_registry.h"
#include "controller/reference.h"
#include "engine/interfaces.h"

namespace ft {

struct LqrOptions {
  double wheelbase_m = 1.4;                           ///< l [m]
  double sample_period_s = 0.2;                       ///< Ts [s]
  double steer_rate_max_radps = 35.0 * M_PI / 180.0;  ///< |u2| bound [rad/s]
  double steer_angle_max_rad = 35.0 * M_PI / 180.0;   ///< |delta| bound [rad]
  double speed_max_mps = 2.0;                         ///< u1 bound, the NMPC's [m/s]
  double weight_lateral_1pm2 = 1.0;                   ///< q_e [1/m^2]
  double weight_heading_1prad2 = 1.0;                 ///< q_psi [1/rad^2]
  double weight_steer_1prad2 = 0.1;                   ///< q_delta [1/rad^2]
  double weight_steer_rate_s2prad2 = 1.0;             ///< r [s^2/rad^2], > 0
  double progress_gain_1ps = 0.5;                     ///< k_s of the along-track loop [1/s]
  double min_design_speed_mps = 0.3;                  ///< v below this designs at this [m/s]
  double search_window_m = 5.0;                       ///< nearest-point window [m]
  int riccati_iterations_max = 2000;                  ///< per sample, from the last solution [-]
  double riccati_tolerance = 1e-10;                   ///< relative change of P that stops it [-]
};

/// The gain of the discrete LQR of the path-error model at ground speed v and steering slip mu.
struct LqrDesign {
  Eigen::Matrix3d A_d = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B_d = Eigen::Vector3d::Zero();
  Eigen::RowVector3d K = Eigen::RowVector3d::Zero();  ///< u2 = -K xi
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();        ///< Riccati solution
  int iterations = 0;
  bool converged = false;
};

/// Solves the design for v [m/s], mu [-] and the feedforward angle delta_ff [rad], iterating the
/// Riccati recursion from `warm` (Q where it is zero). Allocation-free.
LqrDesign designLqr(const LqrOptions& o, double v_mps, double mu, double delta_ff_rad,
                    const Eigen::Matrix3d& warm);

class LqrController final : public Controller {
 public:
  LqrController(const LqrOptions& options, const Reference& reference, bool fixed_params);

  std::string name() const override { return "lqr"; }
  Command feedback(const Estimate& estimate, double t_s) override;
  void prepare(double) override {}
  SolverHealth health() const override { return health_; }

 private:
  LqrOptions o_;
  const Reference& reference_;
  bool fixed_params_;
  double s_progress_m_ = 0.0;
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  SolverHealth health_;
};

/// The LQR's options from the scenario (lqr.*, the NMPC's actuator bounds, Ts).
LqrOptions lqrOptionsFrom(const ScenarioReader& sc);

/// The LQR's registration: its keys (lqr.*), the weights to tune, and its factory.
ControllerComponent lqrComponent();

}  // namespace ft
