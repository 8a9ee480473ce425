#pragma once
// The paper's NMPC (Kraus et al. 2013, Sec. 4.1, Eq. 5; docs/design.md, section 5), solved by one
// real-time iteration per sample (Sec. 4.2; docs/design.md, section 6): multiple shooting,
// generalized Gauss–Newton, full condensing, a dense dual active-set QP on the factor from
// the preparation; or, with NmpcOptions::riccati_step, a Riccati recursion's step wherever no
// constraint but the slack's bound is active (engine/ocp/riccati.h).
//
//   min  1/2 ( sum_{i=0}^{N-1} |s_i - m(x_i, u_i)|^2_D + |(x_ref, y_ref)_N - (x, y)_N|^2_E )
//        + rho s + 1/2 w_s s^2
//   s.t. x_{i+1} = F(x_i, u_i, p),  |u2_i| <= u2_max,  u1_min <= u1_i <= u1_max,
//        -delta_max - s <= delta_i <= delta_max + s  (i = 1..N),  s >= 0
//
// m(x, u) = (x, y, u1, u2), s_i = (x_ref(t_k+i), y_ref(t_k+i), u1_hat_k, 0). Stage 0 is included.
// With NmpcOptions::lateral_weight_factor f != 1 the x, y block of D and E is turned into the
// reference's path frame: R_i' diag(w, f w) R_i, R_i = [cos psi_i, sin psi_i; -sin psi_i,
// cos psi_i] (world to path, psi_i the reference's heading at node i), w = D_x = D_y.
// The steering-angle bounds are soft with one slack s shared by all nodes and an exact penalty
// rho (an L-infinity penalty), so an estimate beyond +-35 deg never makes the QP infeasible while
// keeping the QP at NU N + 1 variables. The factor 1/2 on the tracking terms (Gauss–Newton's
// 1/2 |r|^2) leaves the tracking optimum as Eq. 5's; it only sets the scale rho is measured in.
// On purpose, p is embedded like x_0 rather than lagged by one sample (docs/design.md, section 6,
// and its list of deviations). The shooting state is z = (x, p) with p' = 0, so the preparation
// linearizes at the previous p and the feedback phase takes the new p through the same gradient
// update as x_0.

#include <Eigen/Core>

#include <vector>

#include "controller/wheel_lag_model.h"
#include "engine/ocp/condensing.h"
#include "engine/ocp/qp_solver.h"
#include "engine/ocp/riccati.h"
#include "engine/ocp/rk4_sensitivity.h"
#include "engine/types.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// NMPC options; the defaults are the paper's (Sec. 4.1 and 5).
struct NmpcOptions {
  int horizon = 15;                 ///< N intervals [-]
  double sample_period_s = 0.2;     ///< Ts [s]
  int integrator_steps = 1;         ///< RK4 steps per interval [-]
  double weight_x = 1.0;            ///< D(0,0) [1/m^2]
  double weight_y = 1.0;            ///< D(1,1) [1/m^2]
  double weight_u1 = 5.0;           ///< D(2,2) [s^2/m^2]
  double weight_u2 = 5.0;           ///< D(3,3) [s^2/rad^2]
  double terminal_weight_x = 10.0;  ///< E(0,0) [1/m^2]
  double terminal_weight_y = 10.0;  ///< E(1,1) [1/m^2]
  /// f: the position error weighted in the reference's path frame, across the reference heading
  /// f times along it (the file comment's R_i' diag(w, f w) R_i; w = weight_x = weight_y, at the
  /// terminal node the terminal weights, which must be equal too). 1 = the paper's D and E [-].
  double lateral_weight_factor = 1.0;
  double steer_rate_max_radps = 35.0 * M_PI / 180.0;  ///< |u2| bound [rad/s]
  double steer_angle_max_rad = 35.0 * M_PI / 180.0;   ///< soft |delta| bound [rad]
  double speed_min_mps = 0.0;                         ///< u1 lower bound [m/s]
  /// u1 upper bound [m/s]. 2 m/s, 1.33 times the paper's 1.5 m/s: in soft soil a wheel asked
  /// for more speed digs in rather than pulls, kappa falls, the adaptive controller asks for still
  /// more (slip runaway; with 3 m/s either adaptive estimator's loop ran away on 2 of 8 `mud`
  /// seeds, docs/results.md).
  double speed_max_mps = 2.0;
  double soft_penalty = 1000.0;      ///< rho, exact-penalty weight of the slack [1/rad]
  double slack_weight = 1.0;         ///< w_s, keeps the QP strictly convex [1/rad^2]
  double levenberg_marquardt = 0.0;  ///< added to the condensed Hessian's diagonal [-]
  /// QP iteration cap [-]. Each active bound is an iteration of about 0.5 us; at N = 30 the
  /// catch-up at a run's start holds up to about 60 of them and takes up to 159 iterations.
  int max_qp_iterations = 400;
  int max_failures = 15;  ///< failed samples in a row before the safe stop [-]
  // The next three are false here, the paper's route for a caller of the library; a scenario
  // turns all three on by default (nmpc.riccati_step, nmpc.polynomial_trig, nmpc.warm_start_qp).
  /// The step by the Riccati recursion (engine/ocp/riccati.h) while no constraint but the
  /// slack's bound is active, the dense QP where one is (docs/design.md, section 6); false: the
  /// dense QP every sample, full condensing as the paper's.
  bool riccati_step = false;
  /// The prediction model's motion takes engine/poly_trig.h's sines, cosines and tangents,
  /// four intervals at a time on the kinematic model (KinematicModel::setPolynomialTrig), one
  /// at a time on the wheel-lag model: a shorter preparation, other bits.
  bool polynomial_trig = false;
  /// The dense QP's solve starts from the last dense solve's working set, added to the
  /// factorization in the preparation (ocp::DenseQpSolver::prepareWorkingSet), where that held
  /// at least two constraints: a run's catch-up on its bounds then takes a few iterations of its
  /// feedback instead of one per active bound. The same solutions to the QP's tolerances, other
  /// bits; false = every solve from the unconstrained minimum, as the paper's.
  bool warm_start_qp = false;
};

/// Solver health of the last feedback phase.
struct NmpcStats {
  ocp::QpStatus qp_status = ocp::QpStatus::kOptimal;
  int qp_iterations = 0;
  int active_constraints = 0;
  double step_norm = 0.0;  ///< |w| of the last step
  double slack_rad = 0.0;  ///< steering-angle slack of the plan
  bool fallback = false;   ///< the shifted previous plan was applied
  int consecutive_failures = 0;
  bool safe_stop = false;  ///< the controller has stopped the tractor for good
  /// Largest |delta_i|, i = 1..N, of the plan after the last feedback (the new plan's, or on a
  /// failure the shifted previous one's).
  double plan_max_abs_delta_rad = 0.0;
  /// The last feedback's step was the Riccati recursion's (no QP solved: qp_iterations 0).
  bool riccati_step = false;
};

/// The QP of the last feedback phase that solved one (a Riccati step solves none), kept so tests
/// can check its optimality conditions.
struct NmpcQp {
  Eigen::MatrixXd H, A;
  Eigen::VectorXd g, lb, ub, lbA, ubA;
};

/// The NMPC on a prediction model: KinematicModel (Eq. 1, the state z = (x, p)) or WheelLagModel
/// (Eq. 1 with the wheel-speed loop, z = (x, v, p)). Model concept: that of ocp::Rk4Sensitivity,
/// with x, y, beta, delta at the indices of Ix and u = (u1, u2).
template <class Model>
class NmpcT {
 public:
  static constexpr int NZ = Model::kStates;
  using Vz = Eigen::Matrix<double, NZ, 1>;
  using Integrator = ocp::Rk4Sensitivity<Model>;

  NmpcT(const Model& model, const NmpcOptions& options);

  const NmpcOptions& options() const { return options_; }
  int horizon() const { return N_; }

  /// Sets the guess: every control (u1_guess, 0) and the states integrated from z0.
  void initialize(const Vz& z0, double u1_guess_mps);

  /// Position references (x, y) at the nodes t_k + i Ts, i = 0..N, for the next feedback phase.
  Eigen::Matrix<double, 2, Eigen::Dynamic>& references() { return ref_xy_; }
  /// The reference's heading at the same nodes [rad]. With lateral_weight_factor != 1 the
  /// caller fills it with the references (the weights turn with it); otherwise it is not read.
  Eigen::VectorXd& referenceHeadings() { return ref_heading_; }

  /// Preparation phase: apply the last feedback's expansion of the states, shift the previous
  /// solution (if `shift`), integrate and linearize along the guess, condense, factorize the
  /// condensed Hessian (with riccati_step, while the last QP had no constraint active but the
  /// slack's bound: the Riccati recursion's backward pass instead). No allocation.
  void prepare(bool shift = true);

  /// Feedback phase: embed z0 = (x_hat, p_hat) and the speed reference u1_hat, solve the QP, and
  /// return the command to apply now. On a failed QP the shifted previous plan is applied; after
  /// max_failures failures in a row, a safe stop. Never returns a non-finite command. No
  /// allocation.
  Command feedback(const Vz& z0, double u1_hat_mps);

  const NmpcStats& stats() const { return stats_; }
  /// Planned controls u_0..u_{N-1} and states z_0..z_N after the last feedback. The feedback
  /// phase leaves the states' Gauss–Newton expansion to the next preparation (it is not needed
  /// for the command); states() applies it first if it is still pending.
  const std::vector<ControlVec>& controls() const { return u_; }
  const std::vector<Vz>& states() {
    expandStates();
    return z_;
  }
  const NmpcQp& lastQp() const { return qp_; }
  /// The QP solver of the last feedback (primal and dual solution).
  const ocp::DenseQpSolver& qpSolver() const { return qp_solver_; }

  /// Objective of Eq. 5 plus the slack terms for controls u from z0, by forward simulation.
  double simulatedCost(const Vz& z0, double u1_hat_mps, const std::vector<ControlVec>& u) const;

  /// Gauss–Newton iterated to convergence with a backtracking line search on simulatedCost
  /// (ocp::backtrackingLineSearch), for a fixed z0 and references (the oracle comparison).
  /// Returns the number of iterations, or -1 if it did not converge within max_iterations or the
  /// search found no step of descent (it then takes none).
  int solveToConvergence(const Vz& z0, double u1_hat_mps, int max_iterations, double tol);

 private:
  // Integrates and linearizes along the guess and condenses; with `extend`, z_N is first set to
  // the integration of the last interval.
  void linearize(bool extend);
  bool solveQp(const Vz& z0, double u1_hat_mps, Eigen::VectorXd& w);
  // The dense route's preparation on the current linearization: condense, the QP's H and
  // steering-angle rows, factorize. Sets prepared_.
  void prepareDenseQp();
  // The Riccati recursion's step from z0, into w; false where it breaks a bound or a
  // steering-angle row (the QP's solution then has an active constraint) or is not finite.
  bool riccatiStep(const Vz& z0, double u1_hat_mps, Eigen::VectorXd& w);
  // Node i's position weight, its sqrt as a 2x2 block: diag(sqrt(D_x), sqrt(D_y)) or, with
  // lateral_weight_factor != 1, diag(sqrt(w), sqrt(f w)) R(psi_ref,i).
  Eigen::Matrix2d positionRows(int i) const;
  // positionRows(i) written into the condensing's state rows.
  void setPositionRows();
  // Row r of the Gauss–Newton expansion G_i w of node i's state over G_i's nonzero columns, in
  // column order from +0: the order of Eigen's product G_i * w, whose zero columns would add
  // zero products (the same bits in a build without fused multiply-adds).
  double expansionRow(int i, int r) const;
  // Applies a pending expansion z_i += G_i w + e_i, i = 1..N, of the last successful feedback.
  void expandStates();

  Model model_;
  NmpcOptions options_;
  int N_;
  Integrator integrator_;
  ocp::Condensing<NZ, kNu, 2> cond_;
  ocp::DenseQpSolver qp_solver_;
  ocp::RiccatiRecursion<NZ, kNu, 2> riccati_;
  std::vector<Vz> dz_;              // the Riccati step's states dz_0..dz_N (its expansion)
  bool riccati_prepared_ = false;   // this preparation took the Riccati route
  bool dense_next_ = false;         // the last QP had an active constraint: prepare dense
  bool riccati_expansion_ = false;  // the pending expansion is dz_, not G_i w + e_i

  Eigen::Matrix<double, 2, Eigen::Dynamic> ref_xy_;
  Eigen::VectorXd ref_heading_;
  std::vector<Vz> z_;          // solution / guess states z_0..z_N
  std::vector<ControlVec> u_;  // solution / guess controls u_0..u_{N-1}
  std::vector<Vz> z_next_;     // the linearization's F(z_i, u_i), i < N
  // warm_start_qp: the last feedback solved the dense QP, whose working set (constraint, side)
  // the next preparation of the dense QP reads from the solver and starts the solver from.
  bool working_set_pending_ = false;
  std::vector<int> working_set_;
  std::vector<std::int8_t> working_side_;
  double u1_hat_prep_ = 0.0;   // speed reference the preparation linearized with
  bool prepared_ = false;
  bool expansion_pending_ = false;  // z_1..z_N still await the last feedback's expansion

  // Preparation products used by the feedback phase.
  Eigen::VectorXd dg_du1hat_;   // d g_u / d u1_hat (NU N)
  Eigen::VectorXd delta_base_;  // zbar_i^delta + e_i^delta, i = 1..N
  Eigen::MatrixXd delta_z0_;    // d delta_i / d z0 (N x NZ)
  Eigen::VectorXd w_;           // condensed step (NZ + NU N)
  ocp::QpRowData a_rows_;       // analysis of the QP's steering-angle rows, which are constant

  NmpcQp qp_;
  NmpcStats stats_;
};

/// The paper's NMPC (Eq. 1).
using Nmpc = NmpcT<KinematicModel>;
/// The NMPC with the wheel-speed loop in its model.
using WheelLagNmpc = NmpcT<WheelLagModel>;
extern template class NmpcT<KinematicModel>;
extern template class NmpcT<WheelLagModel>;

}  // namespace ft
