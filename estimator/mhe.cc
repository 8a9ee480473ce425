#include "estimator/mhe.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/ocp/line_search.h"

namespace ft {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Process noise on p while it is held, relative to W_update: small enough to hold p, large
// enough to keep the arrival-cost QR well scaled.
constexpr double kHeldParamNoiseScale = 1e-6;
// Relative rounding level of a window cost (a sum of some 80 squares).
constexpr double kCostRounding = 64.0 * std::numeric_limits<double>::epsilon();

// The window's QP has a bound active only while p or the pose is held (standing, an outage) or p
// reaches its bounds: with defer_inverse most samples form no J0.
ocp::QpOptions qpOptions(const MheOptions& options) {
  ocp::QpOptions o;
  o.max_iterations = options.max_qp_iterations;
  o.defer_inverse = options.defer_inverse;
  return o;
}

}  // namespace

Mhe::Mhe(const KinematicModel& model, const MheOptions& options, bool fixed_params)
    : model_(withPolynomialTrig(model, options.polynomial_trig)),
      options_(options),
      fixed_params_(fixed_params),
      N_(options.horizon),
      integrator_(model_, options.sample_period_s, options.integrator_steps),
      cond_(options.horizon),
      qp_solver_(kNz + kNu * options.horizon, 0, qpOptions(options)),
      qp_solver_gps_lost_(kNz + kNu * options.horizon, 0, qpOptions(options)),
      z_(options.horizon + 1, AugVec::Zero()),
      u_(options.horizon, ControlVec::Zero()),
      z_next_(options.horizon, AugVec::Zero()),
      ys_(options.horizon + 1, Vec3::Zero()),
      valid_(options.horizon + 1, 1),
      yu_(options.horizon, ControlVec::Zero()),
      lm_params_(options.levenberg_marquardt_params) {
  const int nw = cond_.nw();
  H_ = Eigen::MatrixXd::Zero(nw, nw);
  H_fb_ = Eigen::MatrixXd::Zero(nw, nw);
  g_ = Eigen::VectorXd::Zero(nw);
  g_fb_ = Eigen::VectorXd::Zero(nw);
  lb_ = Eigen::VectorXd::Constant(nw, -kInf);
  ub_ = Eigen::VectorXd::Constant(nw, kInf);
  w_ = Eigen::VectorXd::Zero(nw);
  Hw_ = Eigen::VectorXd::Zero(nw);
  jrow_ = Eigen::VectorXd::Zero(nw);
  A_empty_ = Eigen::MatrixXd::Zero(0, nw);
  bA_empty_ = Eigen::VectorXd::Zero(0);
  w_state_ << 1.0 / options_.gps_sigma_m, 1.0 / options_.gps_sigma_m,
      1.0 / options_.steer_angle_sigma_rad;
  w_input_ << 1.0 / options_.wheel_speed_sigma_mps, 1.0 / options_.steer_rate_sigma_radps;
  W_L_ = options_.w_update.cwiseSqrt().cwiseInverse().asDiagonal();
  AugVec held = options_.w_update;
  held.tail<kNp>() *= kHeldParamNoiseScale;
  W_L_hold_ = held.cwiseSqrt().cwiseInverse().asDiagonal();
}

void Mhe::start(const AugVec& z_guess, const AugVec& z_prior, const MatZZ& prior_root) {
  stats_pending_ = false;
  n_ = 0;
  for (AugVec& z : z_) z = z_guess;
  for (ControlVec& u : u_) u.setZero();
  for (Vec3& y : ys_) y.setZero();
  for (ControlVec& y : yu_) y.setZero();
  std::fill(valid_.begin(), valid_.end(), 1);
  zbar_ = z_prior;
  PL_ = prior_root;
  step_pending_ = false;
  stats_ = MheStats{};
  finishPreparation();
}

void Mhe::applyStep() {
  if (!step_pending_) return;
  for (int j = 0; j <= N_; ++j) {
    cond_.addExpansion(j, w_, z_[j]);
    z_[j] += cond_.e(j);
  }
  for (int i = 0; i < N_; ++i) u_[i] += w_.segment<kNu>(cond_.uColumn(i));
  step_pending_ = false;
}

void Mhe::prepare(const ControlVec& u_guess) {
  completeStats();
  applyStep();
  if (n_ == N_) {
    // Smoothed EKF update of the arrival cost at the solved first node, its input held at the
    // estimate, with fresh sensitivities; then the window moves on by one node.
    bool standing = true;
    for (int i = 0; i < n_; ++i)
      standing = standing && std::abs(yu_[i](Ix::u1)) < options_.standing_speed_mps;
    AugVec z1;
    MatZZ X_z;
    MatZU B;
    integrator_.integrate(z_[0], u_[0], z1, X_z, B);
    Vec3 h;
    MatYZ H_z;
    model_.hStateWithJacobian(z_[0], h, H_z);
    const AugVec c = z1 - X_z * z_[0];
    const Vec3 e = h - H_z * z_[0];
    Vec3 v = w_state_;
    if (!valid_[0]) v(0) = v(1) = 0.0;
    const Eigen::Matrix3d V_L = v.asDiagonal();
    arrival_.update(PL_, zbar_, X_z, c, H_z, e, ys_[0], V_L, standing ? W_L_hold_ : W_L_);
    for (int j = 0; j < N_; ++j) {
      z_[j] = z_[j + 1];
      ys_[j] = ys_[j + 1];
      valid_[j] = valid_[j + 1];
    }
    for (int i = 0; i + 1 < N_; ++i) {
      u_[i] = u_[i + 1];
      yu_[i] = yu_[i + 1];
    }
    u_[N_ - 1] = u_guess;
    z_[N_] = integrator_.integrate(z_[N_ - 1], u_guess);
  } else {
    ++n_;
    u_[n_ - 1] = u_guess;
    z_[n_] = integrator_.integrate(z_[n_ - 1], u_guess);
    for (int j = n_ + 1; j <= N_; ++j) z_[j] = z_[n_];
    for (int i = n_; i < N_; ++i) u_[i].setZero();
  }
  finishPreparation();
}

void Mhe::finishPreparation() {
  const int n = n_;
  // The newest node's measurements are not known yet: the predictions stand in (zero residual),
  // with a valid fix; feedback() corrects the gradient (and the Hessian if the fix is invalid).
  ys_[n] = model_.hState(z_[n]);
  valid_[n] = 1;
  if (n > 0) yu_[n - 1] = u_[n - 1];

  standing_ = true;
  for (int i = 0; i < n; ++i)
    standing_ = standing_ && std::abs(yu_[i](Ix::u1)) < options_.standing_speed_mps;
  gps_fixes_ = 0;
  for (int j = 0; j <= n; ++j) gps_fixes_ += valid_[j] ? 1 : 0;

  int turns = 0;
  for (int j = 0; j <= n; ++j)
    if (std::abs(ys_[j](2)) > options_.mu_heuristic_angle_rad) ++turns;
  stats_.mu_heuristic = turns < options_.mu_heuristic_min_count;
  Pe_ = PL_;
  if (stats_.mu_heuristic) {
    Pe_.col(Ix::mu) *= std::sqrt(options_.mu_heuristic_factor);
    const double weight = Pe_.col(Ix::mu).squaredNorm();
    if (weight > 0.0 && weight < options_.mu_heuristic_min_weight)
      Pe_.col(Ix::mu) *= std::sqrt(options_.mu_heuristic_min_weight / weight);
  }
  linearize();
  assemble();
  // GPS dropouts last several samples: after an invalid fix the next one is likely invalid too,
  // and its Hessian is factorized here rather than in the estimation phase, whose tail it set.
  if (prepared_ && n > 0 && !valid_[n - 1]) factorizeWithoutFix(n);
}

void Mhe::factorizeWithoutFix(int n) {
  const auto& Jn = cond_.J(n);
  H_fb_ = H_;
  for (int r = 0; r < 2; ++r) {
    jrow_ = Jn.row(r).transpose();
    for (int c = 0; c < jrow_.size(); ++c) H_fb_.col(c) -= jrow_(c) * jrow_;
  }
  gps_lost_status_ = qp_solver_gps_lost_.factorize(H_fb_);
  if (hold_params_ || hold_pose_) qp_solver_gps_lost_.formInverse();
  gps_lost_factorized_ = true;
}

void Mhe::linearize() {
  const int n = n_;
  integrator_.integrateIntervals(z_.data(), u_.data(), N_, z_next_.data(), &cond_.A(0),
                                 &cond_.B(0));
  for (int i = 0; i < N_; ++i) cond_.c(i) = z_next_[i] - z_[i + 1];
  Vec3 h;
  MatYZ J_h_z;
  for (int j = 0; j <= N_; ++j) {
    auto& Rz = cond_.Rz(j);
    auto& r0 = cond_.r0(j);
    if (j <= n) {
      model_.hStateWithJacobian(z_[j], h, J_h_z);
      Vec3 wy = w_state_;
      if (!valid_[j]) wy(0) = wy(1) = 0.0;
      Rz.noalias() = wy.asDiagonal() * J_h_z;
      r0 = wy.cwiseProduct(h - ys_[j]);
    } else {
      Rz.setZero();
      r0.setZero();
    }
    if (j == N_) break;
    if (j < n) {
      cond_.Ru(j) = w_input_.asDiagonal();
      cond_.q0(j) = w_input_.cwiseProduct(u_[j] - yu_[j]);
    } else {
      // Padding interval of a growing window: a unit residual on the step decouples it.
      cond_.Ru(j).setIdentity();
      cond_.q0(j).setZero();
    }
  }
  cond_.condense();
  // Linearized measurement residuals at w = 0 (the gaps included), for chi2.
  chi2_prep_ = 0.0;
  for (int j = 0; j <= n; ++j) {
    Vec3 rl = cond_.r0(j);
    rl.noalias() += cond_.Rz(j) * cond_.e(j);
    chi2_prep_ += rl.squaredNorm();
    if (j == n) rlin_new_ = rl;
    if (j < n) chi2_prep_ += cond_.q0(j).squaredNorm();
  }
}

void Mhe::assemble() {
  H_ = cond_.H();
  g_ = cond_.g();
  ra_.noalias() = Pe_ * (z_[0] - zbar_);
  H_.topLeftCorner<kNz, kNz>().noalias() += Pe_.transpose() * Pe_;
  g_.head<kNz>().noalias() += Pe_.transpose() * ra_;
  H_.diagonal().array() += options_.levenberg_marquardt;
  H_.diagonal().segment<kNp>(Ix::kappa).array() += lm_params_ - options_.levenberg_marquardt;
  const bool outage = gps_fixes_ < options_.min_gps_fraction * (n_ + 1);
  setBounds(fixed_params_ || standing_ || outage, outage);
  prepared_ = qp_solver_.factorize(H_) == ocp::QpStatus::kOptimal;
  // Held variables are equality bounds, which the solve adds first: it needs J0.
  if (prepared_ && (hold_params_ || hold_pose_)) qp_solver_.formInverse();
  if (!prepared_) stats_.qp_status = qp_solver_.stats().status;
  gps_lost_factorized_ = false;  // a new H_
}

void Mhe::setBounds(bool hold_params, bool hold_pose) {
  hold_params_ = hold_params;
  hold_pose_ = hold_pose;
  for (int i = Ix::x; i <= Ix::beta; ++i) {
    lb_(i) = hold_pose ? 0.0 : -kInf;
    ub_(i) = hold_pose ? 0.0 : kInf;
  }
  for (int p = Ix::kappa; p <= Ix::mu; ++p) {
    if (hold_params) {
      lb_(p) = ub_(p) = 0.0;
    } else {
      lb_(p) = options_.param_min - z_[0](p);
      ub_(p) = options_.param_max - z_[0](p);
    }
  }
}

bool Mhe::solveQp(ocp::DenseQpSolver& solver, const Eigen::VectorXd& g, Eigen::VectorXd& w) {
  const ocp::QpStatus status = solver.solve(g, lb_, ub_, A_empty_, bA_empty_, bA_empty_);
  stats_.qp_status = status;
  stats_.qp_iterations = solver.stats().iterations;
  stats_.active_constraints = solver.stats().active_constraints;
  if (status != ocp::QpStatus::kOptimal || !solver.x().allFinite()) return false;
  w = solver.x();
  // A held p stays bit-exact (the equality bounds hold it only to rounding).
  if (hold_params_) w.segment<kNp>(Ix::kappa).setZero();
  if (hold_pose_) w.segment<3>(Ix::x).setZero();
  return true;
}

bool Mhe::feedback(const Vec3& y_state, bool gps_valid, const ControlVec& y_input) {
  const int n = n_;
  stats_.refactorized = false;
  stats_.gps_lost_prepared = gps_lost_factorized_;
  stats_.fallback = false;
  g_fb_ = g_;
  double chi2 = chi2_prep_;
  bool ok = prepared_ && y_state.allFinite() && (n == 0 || y_input.allFinite());

  if (ok) {
    // Node n's GPS and steering angle: r = w (h - y) moves by -w dy.
    const auto& Jn = cond_.J(n);
    const Vec3 dy = y_state - ys_[n];
    const int first = gps_valid ? 0 : 2;
    for (int r = first; r < kNyState; ++r) {
      const double dr = -w_state_(r) * dy(r);
      g_fb_ += dr * Jn.row(r).transpose();
      chi2 += (rlin_new_(r) + dr) * (rlin_new_(r) + dr) - rlin_new_(r) * rlin_new_(r);
    }
    if (!gps_valid) {
      // The invalid fix's two rows leave the cost: the gradient here, the Hessian downdated and
      // factorized in the preparation during an outage, else here.
      for (int r = 0; r < 2; ++r) {
        jrow_ = Jn.row(r).transpose();
        g_fb_ -= rlin_new_(r) * jrow_;
        chi2 -= rlin_new_(r) * rlin_new_(r);
      }
      if (!gps_lost_factorized_) {
        factorizeWithoutFix(n);
        stats_.refactorized = true;
      }
      // The bounds are the feedback's own: re-decide whether p is held with this fix missing.
      const bool outage = gps_fixes_ - 1 < options_.min_gps_fraction * (n + 1);
      setBounds(fixed_params_ || standing_ || outage, outage);
      ok = gps_lost_status_ == ocp::QpStatus::kOptimal;
      if (!ok) stats_.qp_status = qp_solver_gps_lost_.stats().status;
    }
    if (n > 0) {
      // Interval n-1's wheel speed and steering rate: q = w (u - yu) moves by -w du, which
      // touches only du_{n-1}'s gradient entries.
      const ControlVec& q = cond_.q0(n - 1);
      const ControlVec du = y_input - yu_[n - 1];
      for (int r = 0; r < kNu; ++r) {
        const double dq = -w_input_(r) * du(r);
        g_fb_(cond_.uColumn(n - 1) + r) += w_input_(r) * dq;
        chi2 += (q(r) + dq) * (q(r) + dq) - q(r) * q(r);
      }
    }
  }
  stats_.params_held = hold_params_;
  stats_.pose_held = hold_pose_;
  if (ok) ok = solveQp(gps_valid ? qp_solver_ : qp_solver_gps_lost_, g_fb_, w_);
  if (!ok) {
    w_.setZero();
    stats_.fallback = true;
  }
  chi2_before_step_ = chi2;
  chi2_step_taken_ = ok;
  chi2_gps_valid_ = gps_valid;
  stats_pending_ = true;

  z_hat_ = z_[n];
  z_hat_.noalias() += cond_.G(n) * w_;
  z_hat_ += cond_.e(n);
  if (n > 0) {
    u_hat_ = u_[n - 1] + w_.segment<kNu>(cond_.uColumn(n - 1));
  } else {
    u_hat_ = y_input;
  }
  ys_[n] = y_state;
  valid_[n] = gps_valid ? 1 : 0;
  if (n > 0) yu_[n - 1] = y_input;
  step_pending_ = true;
  return !stats_.fallback;
}

void Mhe::completeStats() const {
  if (!stats_pending_) return;
  stats_pending_ = false;
  double chi2 = chi2_before_step_;
  if (chi2_step_taken_) {
    // chi2 of the measurements after the step, from the quadratic model less the arrival cost
    // and the LM term.
    const Eigen::MatrixXd& H = chi2_gps_valid_ ? H_ : H_fb_;
    Hw_.noalias() = H * w_;
    const AugVec pd = Pe_ * w_.head<kNz>();
    chi2 += 2.0 * (g_fb_.dot(w_) - ra_.dot(pd)) + w_.dot(Hw_) -
            options_.levenberg_marquardt * w_.squaredNorm() - pd.squaredNorm() -
            (lm_params_ - options_.levenberg_marquardt) * w_.segment<kNp>(Ix::kappa).squaredNorm();
  }
  stats_.chi2 = chi2;
  stats_.step_norm = w_.norm();
}

MheWindow Mhe::window() const {
  MheWindow win;
  win.intervals = n_;
  for (int j = 0; j <= n_; ++j) {
    win.y_state.push_back(ys_[j]);
    win.gps_valid.push_back(valid_[j] != 0);
  }
  for (int i = 0; i < n_; ++i) win.y_input.push_back(yu_[i]);
  win.z_prior = zbar_;
  win.prior_root = Pe_;
  win.param_min = options_.param_min;
  win.param_max = options_.param_max;
  win.params_held = hold_params_;
  win.pose_held = hold_pose_;
  return win;
}

double Mhe::windowCost(const MheWindow& win, const AugVec& z0,
                       const std::vector<ControlVec>& u) const {
  double cost = (win.prior_root * (z0 - win.z_prior)).squaredNorm();
  AugVec z = z0;
  for (int j = 0; j <= win.intervals; ++j) {
    Vec3 wy = w_state_;
    if (!win.gps_valid[j]) wy(0) = wy(1) = 0.0;
    cost += wy.cwiseProduct(model_.hState(z) - win.y_state[j]).squaredNorm();
    if (j == win.intervals) break;
    cost += w_input_.cwiseProduct(u[j] - win.y_input[j]).squaredNorm();
    z = integrator_.integrate(z, u[j]);
  }
  return cost;
}

int Mhe::solveToConvergence(int max_iterations, double tol) {
  completeStats();
  applyStep();
  const MheWindow win = window();
  const int n = n_;
  auto rollout = [&]() {
    for (int j = 0; j < n; ++j) z_[j + 1] = integrator_.integrate(z_[j], u_[j]);
    for (int j = n + 1; j <= N_; ++j) z_[j] = z_[n];
  };
  rollout();
  // The damping of p serves the real-time iteration; a converged solve does not need it and
  // would only converge more slowly with it.
  lm_params_ = options_.levenberg_marquardt;
  double cost = windowCost(win, z_[0], u_);
  std::vector<ControlVec> trial_u(u_);
  for (int it = 0; it < max_iterations; ++it) {
    linearize();
    assemble();
    setBounds(win.params_held, win.pose_held);
    if (!prepared_ || !solveQp(qp_solver_, g_, w_)) {
      lm_params_ = options_.levenberg_marquardt_params;
      return -1;
    }
    if (w_.norm() < tol) {
      lm_params_ = options_.levenberg_marquardt_params;
      return it;
    }
    // Near the optimum the decrease drops below the rounding of the cost; the search accepts it.
    AugVec trial_z0 = z_[0];
    const ocp::LineSearchResult ls =
        ocp::backtrackingLineSearch(cost, kCostRounding, [&](double alpha) {
          trial_z0 = z_[0] + alpha * w_.head<kNz>();
          for (int i = 0; i < N_; ++i) {
            trial_u[i] = u_[i] + alpha * w_.segment<kNu>(cond_.uColumn(i));
          }
          return windowCost(win, trial_z0, trial_u);
        });
    if (!ls.accepted) {  // no descent along the Gauss–Newton direction
      lm_params_ = options_.levenberg_marquardt_params;
      return -1;
    }
    cost = ls.cost;
    z_[0] = trial_z0;
    u_ = trial_u;
    rollout();
  }
  lm_params_ = options_.levenberg_marquardt_params;
  return -1;
}

}  // namespace ft
