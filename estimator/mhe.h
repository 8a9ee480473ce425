#pragma once
// The paper's moving horizon estimator (Kraus et al. 2013, Sec. 3.1, Eq. 2; docs/design.md,
// section 4), solved by one real-time iteration per sample (Sec. 4.2; docs/design.md, section 6):
// multiple shooting, generalized Gauss–Newton with Levenberg–Marquardt regularization, full
// condensing, a dense dual active-set QP on the factor from the preparation phase.
//
//   min  |P_e (z_0 - zbar)|^2 + sum_{j=0}^{n} |W_y,j (y_j - h_s(z_j))|^2
//        + sum_{i=0}^{n-1} |W_u (yu_i - u_i)|^2
//   s.t. z_{i+1} = F(z_i, u_i)  (RK4, z = (x, p), p' = 0),   p_min <= kappa, mu <= p_max
//
// Window: n <= M intervals of Ts, nodes t_{k-n} .. t_k; n grows from 0 at start-up to M and then
// stays. Time alignment (docs/design.md, section 4): the GPS and steering-angle measurement taken
// at t_j belongs to node j, the wheel-speed and steering-rate measurement taken at t_j to interval
// j - 1. W_y,j = diag(1/sigma_gps, 1/sigma_gps, 1/sigma_delta) with the GPS entries zero when that
// fix is invalid; W_u = diag(1/sigma_u1, 1/sigma_u2). Decision variables: z_0 and u_0 .. u_{M-1},
// 6 + 2 M = 36. During start-up the intervals n .. M-1 are padding: their inputs carry a unit
// residual on the step and no node after n has a measurement, so they decouple exactly.
//
// P_e is the arrival-cost root P_L with the paper's mu heuristic (Sec. 6): when fewer than two of
// the window's steering-angle readings exceed 10 deg, mu's column is multiplied by sqrt(10)
// (its weight by 10), and in such a window mu's weight is never below a floor. The newest reading
// is not known when the Hessian is prepared; the count uses the window's known readings and the
// predicted delta of the newest node. P_L and zbar follow the smoothed EKF update
// (estimator/arrival_cost.h) once the window is full; beta is never wrapped.
//
// Preparation (before the measurement of t_{k+1}): apply the last step, update the arrival cost
// (window full), shift (or grow) with the just-issued command as the new interval's input guess,
// integrate and linearize, condense, add the arrival cost and the LM term, factorize. The new
// node's measurements are unknown: the preparation uses the prediction (residual zero) and
// assumes a valid GPS fix. Estimation (after it arrives): the new rows enter the gradient
// linearly, g += -J_row' w_row (y - y_pred); an invalid fix removes its two rows from the Hessian
// (a rank-two downdate and a refactorization in the estimation phase, the rare case) — a fake
// measurement is never used. Then the QP, and the estimate z_n + G_n w + e_n. The full expansion of
// the step to every node is left to the next preparation. No allocation in either phase.

#include <Eigen/Core>

#include <vector>

#include "engine/ocp/condensing.h"
#include "engine/ocp/qp_solver.h"
#include "engine/ocp/rk4_sensitivity.h"
#include "engine/types.h"
#include "estimator/arrival_cost.h"
#include "estimator/course_initializer.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// MHE options; the defaults are the paper's (Sec. 3, 5, 6) where it gives them.
/// The wheelbase and the antenna offset d (paper: 0.4 m) come from the KinematicModel.
struct MheOptions {
  int horizon = 15;                        ///< M intervals, 16 nodes [-]
  double sample_period_s = 0.2;            ///< Ts [s]
  int integrator_steps = 1;                ///< RK4 steps per interval [-]
  double gps_sigma_m = 0.03;               ///< per axis [m]
  double steer_angle_sigma_rad = 0.01745;  ///< steering potentiometer [rad]
  double wheel_speed_sigma_mps = 0.1;      ///< u1 measurement [m/s]
  double steer_rate_sigma_radps = 0.1;     ///< u2 measurement [rad/s]
  /// W_update, per-sample process covariance of (x, y, beta, delta, kappa, mu) in the arrival
  /// cost [m^2, m^2, rad^2, rad^2, 1, 1]; rescale if Ts changes.
  AugVec w_update = (AugVec() << 10.0, 10.0, 0.1, 0.1745, 0.001, 0.25).finished();
  /// Standard deviations of the start-up prior P_0 = diag(prior_sigma)^2 on the first node
  /// [m, m, rad, rad, 1, 1]: moderate, so that a start 1 m and 20 deg off is inside it.
  AugVec prior_sigma = (AugVec() << 1.0, 1.0, 0.5, 0.05, 1.0, 1.0).finished();
  /// p_min, lower bound of kappa and mu [-]. 0.2: below it the tractor would advance (or turn)
  /// at a fifth of the commanded rate, which is a stuck vehicle or a sensor fault rather than slip;
  /// the NMPC's steering gain scales with 1/mu, so the bound also caps its amplification at 5.
  double param_min = 0.2;
  double param_max = 1.0;  ///< upper bound of kappa and mu [-]
  /// Levenberg–Marquardt term on the step of the states and inputs, added to the condensed
  /// Hessian's diagonal (cost per unit step squared; the cost is in units of sigma^2).
  double levenberg_marquardt = 1e-4;
  /// Levenberg–Marquardt term on the step of kappa and mu [1]. It vanishes at a converged
  /// solution, but in the real-time iteration, one step per sample, it acts as a random walk of
  /// 1/sqrt(lambda) per sample on p: each sample moves p by the share H_p / (H_p + lambda) of
  /// the Gauss–Newton step. 100 damps p where the window hardly observes it (entering a turn,
  /// mu's Hessian ~ 4) and barely where it does (in a turn ~ 1e3): the counter-measure to the
  /// heuristic the paper's Sec. 7 proposes. Right where the plant is the model (the kinematic
  /// plant, the `kinematic` preset); the scenario default for the Bullet tractor is 1e5 (see
  /// mhe.param_damping).
  double levenberg_marquardt_params = 100.0;
  double mu_heuristic_angle_rad = kMuMinSteerAngle_rad;  ///< |delta| counted as a turn [rad]
  int mu_heuristic_min_count = 2;     ///< turns needed to leave mu's weight alone [-]
  double mu_heuristic_factor = 10.0;  ///< weight factor on mu without turns [-]
  /// Floor on mu's arrival weight without turns [1]: 100 = a prior sigma of at most 0.1.
  double mu_heuristic_min_weight = 100.0;
  /// p is held (dp = 0, no process noise on p) while every |u1| of the window is below [m/s].
  double standing_speed_mps = 0.05;
  /// While fewer than this fraction of the window's nodes have a valid GPS fix [-], p and the
  /// first node's (x, y, beta) are held at the shifted guess, so the window dead-reckons from the
  /// last well-determined solution: without positions kappa and mu are unobservable, and the
  /// paper's W_update leaves the arrival cost almost no memory of position and heading, so the
  /// one or two fixes left at the window's start would otherwise set the heading (a GPS dropout).
  double min_gps_fraction = 0.5;
  int max_qp_iterations = 50;  ///< QP iteration cap [-]
  /// The QP's J0 = L^{-T} formed only where a solve adds a constraint (ocp::QpOptions::
  /// defer_inverse): a shorter preparation for a longer estimation phase.
  bool defer_inverse = false;
  /// The model's motion takes engine/poly_trig.h's sines, cosines and tangents, four intervals
  /// at a time (KinematicModel::setPolynomialTrig): a shorter preparation, other bits. False
  /// here, the library's; a scenario turns it on by default (mhe.polynomial_trig).
  bool polynomial_trig = false;
  StartupOptions startup;      ///< used by MheEstimator, not by the solver
};

/// Health of the last estimation phase.
struct MheStats {
  ocp::QpStatus qp_status = ocp::QpStatus::kNotFactorized;
  int qp_iterations = 0;
  int active_constraints = 0;
  double step_norm = 0.0;     ///< |w| of the last step
  double chi2 = 0.0;          ///< weighted measurement residual sum of squares after the step
  // (step_norm and chi2 are diagnostics, not needed for the estimate: they are computed after
  // the estimation phase, when stats() is first read or the next preparation begins.)
  bool refactorized = false;  ///< an invalid GPS fix made the estimation phase refactor
  /// The preparation had factorized the Hessian without the newest fix (the previous fix was
  /// invalid, so this one was likely to be too); an invalid fix then costs no refactorization.
  bool gps_lost_prepared = false;
  bool fallback = false;      ///< the QP failed; the prediction was handed out
  bool params_held = false;   ///< p was held (standing, fixed parameters, GPS outage)
  bool pose_held = false;     ///< the first node's pose was held (GPS outage)
  bool mu_heuristic = false;  ///< mu's arrival weight was raised in this window
};

/// The nonlinear program of one window, as the last estimation phase solved it (for tests and
/// the oracle): the measurements, the prior with the heuristic applied, the bounds.
struct MheWindow {
  int intervals = 0;                 ///< n
  std::vector<Vec3> y_state;         ///< (gps x, gps y, delta) of nodes 0..n
  std::vector<bool> gps_valid;       ///< of nodes 0..n
  std::vector<ControlVec> y_input;   ///< (u1, u2) of intervals 0..n-1
  AugVec z_prior = AugVec::Zero();   ///< zbar
  MatZZ prior_root = MatZZ::Zero();  ///< P_e (heuristic applied)
  double param_min = 0.2, param_max = 1.0;
  bool params_held = false;  ///< p fixed at z_0's value
  bool pose_held = false;    ///< the first node's (x, y, beta) fixed at z_0's value
};

class Mhe {
 public:
  using Integrator = ocp::Rk4Sensitivity<KinematicModel>;

  /// @param fixed_params hold kappa = mu at the start guess (the no-adaptation ablation).
  Mhe(const KinematicModel& model, const MheOptions& options, bool fixed_params = false);

  const MheOptions& options() const { return options_; }
  int horizon() const { return N_; }
  /// Active intervals n of the window.
  int intervals() const { return n_; }

  /// Starts a window of one node (n = 0) with the guess z_guess and the prior (z_prior,
  /// prior_root) on it, and prepares it. The first feedback() embeds that node's measurement.
  void start(const AugVec& z_guess, const AugVec& z_prior, const MatZZ& prior_root);

  /// Estimation phase: embeds the newest measurement (node n's GPS and steering angle, interval
  /// n-1's wheel speed and steering rate; the latter are ignored while n = 0), solves the QP.
  /// Returns false (and hands out the prediction) if the QP failed. No allocation.
  bool feedback(const Vec3& y_state, bool gps_valid, const ControlVec& y_input);

  /// Preparation phase for the next sample; u_guess is the input guess of the new interval (the
  /// command just issued). No allocation.
  void prepare(const ControlVec& u_guess);

  /// Estimate at the newest node after the last feedback: (x, p).
  const AugVec& estimate() const { return z_hat_; }
  /// Estimated input of the newest interval (u_hat_{n-1}); the measured one while n = 0.
  const ControlVec& latestInput() const { return u_hat_; }
  /// Health of the last feedback. Its chi2 and step_norm are computed here at the first call
  /// after a feedback (or by the next prepare(), whichever comes first), outside the estimation
  /// phase. No allocation.
  const MheStats& stats() const {
    completeStats();
    return stats_;
  }
  /// Prior of the arrival cost (before the heuristic).
  const AugVec& priorMean() const { return zbar_; }
  const MatZZ& priorRoot() const { return PL_; }

  /// Applies the last step to every node (done by prepare(); idempotent). Afterwards states()
  /// and controls() hold the solution of the last feedback.
  void applyStep();
  const std::vector<AugVec>& states() const { return z_; }
  const std::vector<ControlVec>& controls() const { return u_; }

  /// The program of the last feedback (allocates; not for the loop).
  MheWindow window() const;
  /// Objective of `window` for (z0, u_0..u_{n-1}) by forward simulation (allocation-free).
  double windowCost(const MheWindow& window, const AugVec& z0,
                    const std::vector<ControlVec>& u) const;

  /// Gauss–Newton iterated on the window of the last feedback, from the current solution, with a
  /// backtracking line search on windowCost (ocp::backtrackingLineSearch; the oracle comparison).
  /// Returns the iterations, or -1 without convergence (step norm below tol) within
  /// max_iterations or when the search finds no step of descent (it then takes none). Allocates.
  int solveToConvergence(int max_iterations, double tol);

 private:
  void linearize();
  void finishPreparation();
  void assemble();
  void setBounds(bool hold_params, bool hold_pose);
  bool solveQp(ocp::DenseQpSolver& solver, const Eigen::VectorXd& g, Eigen::VectorXd& w);
  /// H_fb_ = H_ without node n's GPS rows, factorized into qp_solver_gps_lost_.
  void factorizeWithoutFix(int n);
  /// chi2 and step_norm of the last feedback into stats_, if not yet done: they read only what
  /// the feedback left (w_, g_fb_, the Hessian it solved with, Pe_, ra_) before a preparation
  /// changes it.
  void completeStats() const;

  KinematicModel model_;
  MheOptions options_;
  bool fixed_params_;
  int N_;
  int n_ = 0;
  Integrator integrator_;
  ocp::Condensing<kNz, kNu, kNyState> cond_;
  ocp::DenseQpSolver qp_solver_;
  ocp::DenseQpSolver qp_solver_gps_lost_;  // H_fb_'s factorization (the newest fix invalid)
  MheArrivalCost arrival_;

  // Residual weights: a node's state rows (gps x, gps y, delta), an interval's input rows.
  Vec3 w_state_;        // (1/sigma_gps, 1/sigma_gps, 1/sigma_delta)
  ControlVec w_input_;  // (1/sigma_u1, 1/sigma_u2)
  MatZZ W_L_;           // root of W_update^{-1}
  MatZZ W_L_hold_;      // the same with no process noise on p (standing)

  // Window: guess / solution and measurements.
  std::vector<AugVec> z_;         // z_0 .. z_M
  std::vector<ControlVec> u_;     // u_0 .. u_{M-1}
  std::vector<AugVec> z_next_;    // the linearization's F(z_i, u_i), i < M
  std::vector<Vec3> ys_;          // state measurements of nodes 0..M (node n: the prediction)
  std::vector<char> valid_;       // GPS valid of nodes 0..M
  std::vector<ControlVec> yu_;    // input measurements of intervals 0..M-1
  double lm_params_;              // LM term on p in force
  AugVec zbar_ = AugVec::Zero();  // arrival-cost prior
  MatZZ PL_ = MatZZ::Identity();  // its root
  MatZZ Pe_ = MatZZ::Identity();  // the root in this window's cost (heuristic applied)
  bool hold_params_ = false;      // p held in the last QP
  bool hold_pose_ = false;        // the first node's (x, y, beta) held in the last QP
  bool standing_ = false;         // every |u1| of the window below standing_speed_mps
  int gps_fixes_ = 0;             // valid fixes of the window, the newest counted as valid

  // Preparation products.
  Eigen::MatrixXd H_;           // condensed Hessian with the arrival cost and LM (valid fix)
  Eigen::MatrixXd H_fb_;        // the Hessian without the newest GPS rows (invalid fix)
  bool gps_lost_factorized_ = false;  // qp_solver_gps_lost_ holds H_fb_ of this window
  ocp::QpStatus gps_lost_status_ = ocp::QpStatus::kNotFactorized;
  Eigen::VectorXd g_;           // condensed gradient
  Eigen::VectorXd g_fb_;        // gradient with the new measurement
  Eigen::VectorXd lb_, ub_;     // step bounds
  Eigen::VectorXd w_;           // step
  mutable Eigen::VectorXd Hw_;  // H w, for chi2
  Eigen::VectorXd jrow_;        // a row of a residual Jacobian, contiguous
  AugVec ra_ = AugVec::Zero();  // arrival residual P_e (z_0 - zbar) at the linearization
  Eigen::MatrixXd A_empty_;     // no general constraints
  Eigen::VectorXd bA_empty_;
  Vec3 rlin_new_ = Vec3::Zero();  // linearized state residual of node n at w = 0
  double chi2_prep_ = 0.0;        // sum of squared linearized measurement residuals at w = 0
  bool prepared_ = false;
  bool step_pending_ = false;

  AugVec z_hat_ = AugVec::Zero();
  ControlVec u_hat_ = ControlVec::Zero();
  mutable MheStats stats_;
  // What completeStats() needs of the last feedback: chi2 before the step's terms, whether a step
  // was taken and with which Hessian (H_ for a valid fix, H_fb_ without it).
  mutable bool stats_pending_ = false;
  double chi2_before_step_ = 0.0;
  bool chi2_step_taken_ = false;
  bool chi2_gps_valid_ = true;
};

}  // namespace ft
