#include "controller/nmpc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/ocp/line_search.h"

namespace ft {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative rounding error of simulatedCost (a sum of ~2N+2 terms along a rollout). Cost changes
// below it are noise: without this allowance the line search rejects the last Gauss–Newton steps
// (|w| ~ 1e-8) at random and the step-norm test is never reached for tol below ~1e-8.
constexpr double kCostRoundoff = 100.0 * std::numeric_limits<double>::epsilon();

}  // namespace

template <class Model>
NmpcT<Model>::NmpcT(const Model& model, const NmpcOptions& options)
    : model_(withPolynomialTrig(model, options.polynomial_trig)),
      options_(options),
      N_(options.horizon),
      integrator_(model_, options.sample_period_s, options.integrator_steps),
      cond_(options.horizon),
      qp_solver_(kNu * options.horizon + 1, 2 * options.horizon,
                 ocp::QpOptions{options.max_qp_iterations}),
      riccati_(options.horizon),
      dz_(options.horizon + 1, Vz::Zero()),
      ref_xy_(Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, options.horizon + 1)),
      ref_heading_(Eigen::VectorXd::Zero(options.horizon + 1)),
      z_(options.horizon + 1, Vz::Zero()),
      u_(options.horizon, ControlVec::Zero()),
      z_next_(options.horizon, Vz::Zero()),
      working_set_(kNu * options.horizon + 1 + 2 * options.horizon, 0),
      working_side_(kNu * options.horizon + 1 + 2 * options.horizon, 0),
      dg_du1hat_(Eigen::VectorXd::Zero(kNu * options.horizon)),
      delta_base_(Eigen::VectorXd::Zero(options.horizon + 1)),
      delta_z0_(Eigen::MatrixXd::Zero(options.horizon + 1, NZ)),
      w_(Eigen::VectorXd::Zero(NZ + kNu * options.horizon)) {
  const int n = kNu * N_ + 1, m = 2 * N_;
  qp_.H = Eigen::MatrixXd::Zero(n, n);
  qp_.A = Eigen::MatrixXd::Zero(m, n);
  qp_.g = Eigen::VectorXd::Zero(n);
  qp_.lb = Eigen::VectorXd::Zero(n);
  qp_.ub = Eigen::VectorXd::Zero(n);
  qp_.lbA = Eigen::VectorXd::Zero(m);
  qp_.ubA = Eigen::VectorXd::Zero(m);
  if (options_.lateral_weight_factor != 1.0 &&
      (options_.weight_x != options_.weight_y ||
       options_.terminal_weight_x != options_.terminal_weight_y)) {
    throw std::invalid_argument(
        "Nmpc: weights in the path frame (lateral_weight_factor != 1) need weight_x == weight_y "
        "and terminal_weight_x == terminal_weight_y");
  }
  // Residual Jacobians: the state rows pick x, y (constant unless the weights turn with the
  // reference's heading); the input rows are diag(sqrt(D_u)).
  const double su1 = std::sqrt(options_.weight_u1), su2 = std::sqrt(options_.weight_u2);
  for (int i = 0; i <= N_; ++i) {
    cond_.Rz(i).setZero();
    if (i < N_) cond_.Ru(i) = Eigen::Vector2d(su1, su2).asDiagonal();
  }
  setPositionRows();
  // The steering-angle rows: delta_i depends on u2_0..u2_{i-1} with coefficient Ts (delta' = u2),
  // and on the slack with -1 (upper) / +1 (lower). Rows 2(i-1) upper, 2(i-1)+1 lower.
  const double Ts = options_.sample_period_s;
  for (int i = 1; i <= N_; ++i) {
    for (int j = 0; j < i; ++j) {
      qp_.A(2 * (i - 1), kNu * j + Ix::u2) = Ts;
      qp_.A(2 * (i - 1) + 1, kNu * j + Ix::u2) = Ts;
    }
    qp_.A(2 * (i - 1), n - 1) = -1.0;
    qp_.A(2 * (i - 1) + 1, n - 1) = 1.0;
  }
  a_rows_ = ocp::DenseQpSolver::analyzeRows(qp_.A);  // A never changes
}

template <class Model>
Eigen::Matrix2d NmpcT<Model>::positionRows(int i) const {
  const bool terminal = i == N_;
  const double wx = terminal ? options_.terminal_weight_x : options_.weight_x;
  const double wy = terminal ? options_.terminal_weight_y : options_.weight_y;
  Eigen::Matrix2d rows = Eigen::Matrix2d::Zero();
  if (options_.lateral_weight_factor == 1.0) {
    rows(0, 0) = std::sqrt(wx);
    rows(1, 1) = std::sqrt(wy);
    return rows;
  }
  // Row 0 the along-track error, row 1 the lateral one (left of the heading), each scaled.
  const double c = std::cos(ref_heading_(i)), s = std::sin(ref_heading_(i));
  const double sa = std::sqrt(wx), sl = std::sqrt(options_.lateral_weight_factor * wx);
  rows << sa * c, sa * s, -sl * s, sl * c;
  return rows;
}

template <class Model>
void NmpcT<Model>::setPositionRows() {
  for (int i = 0; i <= N_; ++i) {
    const Eigen::Matrix2d rows = positionRows(i);
    cond_.Rz(i).col(Ix::x) = rows.col(0);
    cond_.Rz(i).col(Ix::y) = rows.col(1);
  }
}

template <class Model>
void NmpcT<Model>::initialize(const Vz& z0, double u1_guess_mps) {
  expansion_pending_ = false;
  z_[0] = z0;
  for (int i = 0; i < N_; ++i) {
    u_[i] = ControlVec(u1_guess_mps, 0.0);
    z_[i + 1] = integrator_.integrate(z_[i], u_[i]);
  }
  u1_hat_prep_ = u1_guess_mps;
  stats_ = NmpcStats{};
  prepared_ = false;
  riccati_prepared_ = false;
  dense_next_ = false;
  riccati_expansion_ = false;
  working_set_pending_ = false;
}

template <class Model>
void NmpcT<Model>::linearize(bool extend) {
  if (options_.lateral_weight_factor != 1.0) setPositionRows();  // they turn with the reference
  integrator_.integrateIntervals(z_.data(), u_.data(), N_, z_next_.data(), &cond_.A(0),
                                 &cond_.B(0));
  if (extend) z_[N_] = z_next_[N_ - 1];  // the shifted guess's new last state
  for (int i = 0; i <= N_; ++i) {
    if (i < N_) {
      cond_.c(i) = z_next_[i] - z_[i + 1];
      cond_.q0(i) = cond_.Ru(i) * ControlVec(u_[i](Ix::u1) - u1_hat_prep_, u_[i](Ix::u2));
    }
    cond_.r0(i) = cond_.Rz(i).col(Ix::x) * (z_[i](Ix::x) - ref_xy_(0, i)) +
                  cond_.Rz(i).col(Ix::y) * (z_[i](Ix::y) - ref_xy_(1, i));
  }
}

template <class Model>
double NmpcT<Model>::expansionRow(int i, int r) const {
  // G_i is zero past column uColumn(i); a zero column would add a zero product.
  const double* G = cond_.G(i).data();
  const int cols = cond_.uColumn(i);
  double s = 0.0;
  for (int c = 0; c < cols; ++c) s = G[NZ * c + r] * w_(c) + s;
  return s;
}

template <class Model>
void NmpcT<Model>::expandStates() {
  if (!expansion_pending_) return;
  expansion_pending_ = false;
  if (riccati_expansion_) {  // the Riccati step's rollout is G_i w + e_i
    for (int i = 1; i <= N_; ++i) z_[i] += dz_[i];
    return;
  }
  for (int i = 1; i <= N_; ++i) {
    // Every row at once, each row's sum the expression of expansionRow(), so that a compiler
    // that contracts it into fused multiply-adds does so in both.
    cond_.addExpansion(i, w_, z_[i]);
    z_[i] += cond_.e(i);
  }
}

template <class Model>
void NmpcT<Model>::prepare(bool shift) {
  expandStates();
  if (shift) {
    for (int i = 0; i < N_; ++i) z_[i] = z_[i + 1];
    for (int i = 0; i + 1 < N_; ++i) u_[i] = u_[i + 1];
  }
  // On a shift the new last state is the integration of the last interval, which the
  // linearization does anyway (its gap is then zero).
  linearize(shift);
  riccati_prepared_ = false;
  if (options_.riccati_step && !dense_next_) {
    // q0_i(u1) = sqrt(w_u1) (u1_i - u1_hat): the input gradient moves by -w_u1 per unit of u1_hat.
    riccati_prepared_ = riccati_.factorize(cond_, options_.levenberg_marquardt,
                                           ControlVec(-options_.weight_u1, 0.0));
    prepared_ = riccati_prepared_;
    if (riccati_prepared_) return;
  }
  prepareDenseQp();
}

template <class Model>
void NmpcT<Model>::prepareDenseQp() {
  // z0 is embedded (fixed in feedback): H is needed for the inputs only, mirrored as it is
  // copied into the QP.
  cond_.condense(true, false);
  const int nu = kNu * N_, n = nu + 1;
  // The input block of the condensed H (its lower triangle), mirrored as it is copied.
  const Eigen::MatrixXd& H = cond_.H();
  for (int j = 0; j < nu; ++j) {
    const double* src = H.col(NZ + j).data() + NZ;
    double* dst = qp_.H.col(j).data();
    ocp::kernels::copy(dst, src, j, nu);
    for (int i = j + 1; i < nu; ++i) qp_.H(j, i) = src[i];
  }
  qp_.H.topLeftCorner(nu, nu).diagonal().array() += options_.levenberg_marquardt;
  qp_.H(n - 1, n - 1) = options_.slack_weight;
  // q0_i(u1) = sqrt(w_u1) (u1_i - u1_hat), so d g / d u1_hat = -w_u1 at every u1 entry.
  dg_du1hat_.setZero();
  for (int i = 0; i < N_; ++i) dg_du1hat_(kNu * i + Ix::u1) = -options_.weight_u1;
  for (int i = 1; i <= N_; ++i) {
    delta_base_(i) = z_[i](Ix::delta) + cond_.e(i)(Ix::delta);
    delta_z0_.row(i) = cond_.G(i).row(Ix::delta).head(NZ);
  }
  // The last dense solve's working set, read before the factorization starts a new one.
  int working = 0;
  if (working_set_pending_) {
    for (int c = 0; c < n + 2 * N_; ++c) {
      const int side = qp_solver_.activeSide(c);
      if (side == 0) continue;
      working_set_[working] = c;
      working_side_[working++] = static_cast<std::int8_t>(side);
    }
  }
  working_set_pending_ = false;
  prepared_ = qp_solver_.factorize(qp_.H) == ocp::QpStatus::kOptimal;
  // One constraint (the slack's bound, most samples) is added in one iteration from a cold
  // start too.
  if (prepared_ && working >= 2) {
    qp_solver_.prepareWorkingSet(working_set_.data(), working_side_.data(), working, qp_.A);
  }
}

template <class Model>
bool NmpcT<Model>::riccatiStep(const Vz& z0, double u1_hat_mps, Eigen::VectorXd& w) {
  const int nu = kNu * N_;
  const Vz dz0 = z0 - z_[0];
  riccati_.solve(cond_, dz0, w.tail(nu), u1_hat_mps - u1_hat_prep_, &dz_);
  // The QP's bounds and steering-angle rows at the slack's bound s = 0: where the unconstrained
  // step keeps them all, it is the QP's solution.
  const double rate = options_.steer_rate_max_radps, dmax = options_.steer_angle_max_rad;
  for (int i = 0; i < N_; ++i) {
    const double u1 = u_[i](Ix::u1) + w(NZ + kNu * i + Ix::u1);
    const double u2 = u_[i](Ix::u2) + w(NZ + kNu * i + Ix::u2);
    if (!(u1 >= options_.speed_min_mps && u1 <= options_.speed_max_mps)) return false;
    if (!(std::abs(u2) <= rate)) return false;
    if (!(std::abs(z_[i + 1](Ix::delta) + dz_[i + 1](Ix::delta)) <= dmax)) return false;
  }
  w.head<NZ>() = dz0;
  stats_.qp_status = ocp::QpStatus::kOptimal;
  stats_.qp_iterations = 0;
  stats_.active_constraints = 1;  // the slack's bound
  stats_.slack_rad = 0.0;
  stats_.riccati_step = true;
  return true;
}

template <class Model>
bool NmpcT<Model>::solveQp(const Vz& z0, double u1_hat_mps, Eigen::VectorXd& w) {
  const int nu = kNu * N_, n = nu + 1;
  working_set_pending_ = false;
  if (riccati_prepared_) {
    if (riccatiStep(z0, u1_hat_mps, w)) return true;
    // A constraint is active: the dense route, prepared now, and in the next preparations for
    // as long as the QP keeps one active.
    riccati_prepared_ = false;
    prepareDenseQp();
    if (!prepared_) {
      stats_.qp_status = ocp::QpStatus::kNotConvex;
      return false;
    }
  }
  Vz dz0 = z0 - z_[0];
  qp_.g.head(nu) = cond_.g().tail(nu);
  cond_.addInitialStateGradient(dz0, qp_.g.head(nu));
  qp_.g.head(nu) += dg_du1hat_ * (u1_hat_mps - u1_hat_prep_);
  qp_.g(n - 1) = options_.soft_penalty;
  for (int i = 0; i < N_; ++i) {
    qp_.lb(kNu * i + Ix::u1) = options_.speed_min_mps - u_[i](Ix::u1);
    qp_.ub(kNu * i + Ix::u1) = options_.speed_max_mps - u_[i](Ix::u1);
    qp_.lb(kNu * i + Ix::u2) = -options_.steer_rate_max_radps - u_[i](Ix::u2);
    qp_.ub(kNu * i + Ix::u2) = options_.steer_rate_max_radps - u_[i](Ix::u2);
  }
  qp_.lb(n - 1) = 0.0;
  qp_.ub(n - 1) = kInf;
  const double dmax = options_.steer_angle_max_rad;
  for (int i = 1; i <= N_; ++i) {
    const double d = delta_base_(i) + delta_z0_.row(i).dot(dz0);
    qp_.lbA(2 * (i - 1)) = -kInf;
    qp_.ubA(2 * (i - 1)) = dmax - d;
    qp_.lbA(2 * (i - 1) + 1) = -dmax - d;
    qp_.ubA(2 * (i - 1) + 1) = kInf;
  }
  const ocp::QpStatus status =
      qp_solver_.solve(qp_.g, qp_.lb, qp_.ub, qp_.A, qp_.lbA, qp_.ubA, &a_rows_);
  stats_.qp_status = status;
  stats_.qp_iterations = qp_solver_.stats().iterations;
  stats_.active_constraints = qp_solver_.stats().active_constraints;
  dense_next_ = true;
  if (status != ocp::QpStatus::kOptimal) return false;
  working_set_pending_ = options_.warm_start_qp;
  const auto x = qp_solver_.x();
  if (!x.allFinite()) return false;
  w.head<NZ>() = dz0;
  w.tail(nu) = x.head(nu);
  stats_.slack_rad = x(n - 1);
  // Only the slack's bound active: the next preparation may take the Riccati route again.
  dense_next_ = !(stats_.active_constraints == 1 && stats_.slack_rad == 0.0);
  return true;
}

template <class Model>
Command NmpcT<Model>::feedback(const Vz& z0, double u1_hat_mps) {
  // A feedback without a preparation since the last one (a caller that repeats the phase)
  // starts from the expanded plan, as the preparation would.
  expandStates();
  stats_.fallback = false;
  stats_.riccati_step = false;
  // The plan's steering angles as they stand: what a failed or stopped sample reports.
  double plan_delta = 0.0;
  for (int i = 1; i <= N_; ++i) plan_delta = std::max(plan_delta, std::abs(z_[i](Ix::delta)));
  stats_.plan_max_abs_delta_rad = plan_delta;
  bool ok = false;
  if (!stats_.safe_stop && prepared_ && z0.allFinite() && std::isfinite(u1_hat_mps)) {
    ok = solveQp(z0, u1_hat_mps, w_);
  } else if (!prepared_) {
    stats_.qp_status = ocp::QpStatus::kNotConvex;
  } else if (!stats_.safe_stop) {
    stats_.qp_status = ocp::QpStatus::kNonFinite;
  }
  if (stats_.safe_stop) return Command{0.0, 0.0, true};

  if (ok) {
    stats_.consecutive_failures = 0;
    stats_.step_norm = w_.norm();
    for (int i = 0; i < N_; ++i) u_[i] += w_.segment<kNu>(NZ + kNu * i);
    // The Gauss–Newton expansion step (the states follow the linearized dynamics) waits for the
    // next preparation, which is the first to read the states; only the plan's steering angles
    // are needed now, for its health.
    z_[0] = z0;
    expansion_pending_ = true;
    riccati_expansion_ = stats_.riccati_step;
    double max_delta = 0.0;
    for (int i = 1; i <= N_; ++i) {
      const double delta = riccati_expansion_ ? z_[i](Ix::delta) + dz_[i](Ix::delta)
                                              : (z_[i](Ix::delta) + expansionRow(i, Ix::delta)) +
                                                    cond_.e(i)(Ix::delta);
      max_delta = std::max(max_delta, std::abs(delta));
    }
    stats_.plan_max_abs_delta_rad = max_delta;
    u1_hat_prep_ = u1_hat_mps;
  } else {
    stats_.fallback = true;
    stats_.step_norm = 0.0;
    if (++stats_.consecutive_failures >= options_.max_failures) {
      stats_.safe_stop = true;
      return Command{0.0, 0.0, true};
    }
  }
  // u_[0] is the new plan's first control, or the shifted previous plan's on failure.
  Command cmd;
  cmd.u1_mps = std::clamp(u_[0](Ix::u1), options_.speed_min_mps, options_.speed_max_mps);
  cmd.u2_radps =
      std::clamp(u_[0](Ix::u2), -options_.steer_rate_max_radps, options_.steer_rate_max_radps);
  if (!std::isfinite(cmd.u1_mps) || !std::isfinite(cmd.u2_radps)) {
    stats_.safe_stop = true;
    return Command{0.0, 0.0, true};
  }
  return cmd;
}

template <class Model>
double NmpcT<Model>::simulatedCost(const Vz& z0, double u1_hat_mps,
                                   const std::vector<ControlVec>& u) const {
  Vz z = z0;
  double cost = 0.0, slack = 0.0;
  auto positionCost = [&](int i) {
    const Eigen::Vector2d e(z(Ix::x) - ref_xy_(0, i), z(Ix::y) - ref_xy_(1, i));
    if (options_.lateral_weight_factor != 1.0) return (positionRows(i) * e).squaredNorm();
    const bool terminal = i == N_;
    return (terminal ? options_.terminal_weight_x : options_.weight_x) * e.x() * e.x() +
           (terminal ? options_.terminal_weight_y : options_.weight_y) * e.y() * e.y();
  };
  for (int i = 0; i < N_; ++i) {
    const double e1 = u[i](Ix::u1) - u1_hat_mps, e2 = u[i](Ix::u2);
    cost += positionCost(i) + options_.weight_u1 * e1 * e1 + options_.weight_u2 * e2 * e2;
    z = integrator_.integrate(z, u[i]);
    slack = std::max(slack, std::abs(z(Ix::delta)) - options_.steer_angle_max_rad);
  }
  cost += positionCost(N_);
  // Gauss–Newton minimises 1/2 |r|^2; the slack enters as rho s + 1/2 w_s s^2.
  slack = std::max(slack, 0.0);
  return 0.5 * cost + options_.soft_penalty * slack + 0.5 * options_.slack_weight * slack * slack;
}

template <class Model>
int NmpcT<Model>::solveToConvergence(const Vz& z0, double u1_hat_mps, int max_iterations,
                                     double tol) {
  u1_hat_prep_ = u1_hat_mps;
  stats_.safe_stop = false;
  expansion_pending_ = false;  // the rollout below sets the states
  std::vector<ControlVec> trial(u_);
  auto rollout = [&](const std::vector<ControlVec>& u) {
    z_[0] = z0;
    for (int i = 0; i < N_; ++i) z_[i + 1] = integrator_.integrate(z_[i], u[i]);
  };
  rollout(u_);
  double cost = simulatedCost(z0, u1_hat_mps, u_);
  for (int it = 0; it < max_iterations; ++it) {
    prepare(false);
    if (!prepared_ || !solveQp(z0, u1_hat_mps, w_)) return -1;
    const double step = w_.tail(kNu * N_).norm();
    if (step < tol) return it;
    // Backtracking on the exact (simulated) objective.
    const ocp::LineSearchResult ls =
        ocp::backtrackingLineSearch(cost, kCostRoundoff, [&](double alpha) {
          for (int i = 0; i < N_; ++i) trial[i] = u_[i] + alpha * w_.segment<kNu>(NZ + kNu * i);
          return simulatedCost(z0, u1_hat_mps, trial);
        });
    if (!ls.accepted) return -1;  // no descent along the Gauss–Newton direction
    cost = ls.cost;
    u_ = trial;
    rollout(u_);
  }
  return -1;
}

template class NmpcT<KinematicModel>;
template class NmpcT<WheelLagModel>;

}  // namespace ft
