// An independent oracle for the NMPC (docs/design.md, section 6). Ipopt solves the nonlinear
// program of one NMPC sample, stated here from scratch by single shooting over the same RK4
// discretization; Nmpc::solveToConvergence (Gauss–Newton with a line search) must reach the same
// optimum, and one real-time iteration from the shifted previous solution must land close to it.
//
// The program, exactly the Nmpc's (controller/nmpc.h, Nmpc::simulatedCost):
//
//   min_{u_0..u_{N-1}, s}  1/2 sum_{i=0}^{N-1} ( w_x ex_i^2 + w_y ey_i^2 + w_u1 (u1_i - u1_hat)^2
//                                               + w_u2 u2_i^2 )
//                          + 1/2 ( E_x ex_N^2 + E_y ey_N^2 ) + rho s + 1/2 w_s s^2
//   s.t. z_{i+1} = F(z_i, u_i) (RK4, eliminated by forward simulation from the fixed z_0),
//        u1_min <= u1_i <= u1_max,  |u2_i| <= u2_max,  s >= 0,
//        delta_i - s <= delta_max,  delta_i + s >= -delta_max   (i = 1..N),
//
// with ex_i = x_i - x_ref_i, ey_i = y_i - y_ref_i; with a lateral weight factor f != 1 the
// position terms are w a_i^2 + f w l_i^2 instead (w = w_x = w_y, terminal E_x = E_y), a_i and l_i
// the error along and across the reference's heading at node i. Variables w = (u1_0, u2_0, ...,
// u1_{N-1}, u2_{N-1}, s). Nothing of the Nmpc's condensing or QP is used; the RK4 map and its
// sensitivities come from ft::ocp::Rk4Sensitivity, tested separately against finite differences.
// Frames: world x east, y north; heading from +x, counter-clockwise. SI units.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wdeprecated-copy"
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#pragma GCC diagnostic pop

#include "controller/nmpc.h"
#include "engine/ocp/rk4_sensitivity.h"
#include "engine/types.h"
#include "vehicle/kinematic_model.h"

namespace ft {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Agreement demanded of the Gauss–Newton optimum.
constexpr double kControlTol = 1e-5;  // max |u_gn - u_ipopt| [m/s or rad/s]
constexpr double kCostRelTol = 1e-6;  // |J_gn - J_ipopt| / |J_ipopt| [-]
// Gauss–Newton termination: the norm of the full QP step [-]. GN converges linearly here (2 to 42
// iterations on these cases), so the distance to the optimum is a small multiple of the last step.
constexpr double kGaussNewtonStepTol = 1e-10;
constexpr int kGaussNewtonMaxIterations = 500;
// Ipopt: tolerance of the optimality error, in the program's own units (no scaling).
constexpr double kIpoptTol = 1e-10;
// One real-time iteration from the shifted guess is a sanity check only, not an optimum: its
// distance to the optimum (max |du|, unless a case says otherwise), and at least this contraction
// of the shifted guess's distance.
constexpr double kRtiControlTol = 0.05;
constexpr double kRtiContraction = 0.5;
// Active-set statements about a case's optimum (it tests what its name says).
constexpr double kActiveTol = 1e-7;

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using RefXY = Eigen::Matrix<double, 2, Eigen::Dynamic>;

/// The data of one NMPC sample: fixed initial state, speed reference, node references 0..N.
struct Sample {
  AugVec z0 = AugVec::Zero();
  double u1_hat_mps = 0.0;
  RefXY ref_xy;
  VecX ref_heading;  ///< the reference's heading at the nodes [rad]
};

// ---------------------------------------------------------------------------------------------
// The NMPC program of one sample by single shooting, with exact first derivatives.

class ShootingProgram {
 public:
  ShootingProgram(const KinematicModel& model, const NmpcOptions& options, const Sample& sample)
      : options_(options),
        N_(options.horizon),
        F_(model, options.sample_period_s, options.integrator_steps),
        sample_(sample) {}

  int horizon() const { return N_; }
  int numVariables() const { return kNu * N_ + 1; }
  int numConstraints() const { return 2 * N_; }
  int slackIndex() const { return kNu * N_; }
  const NmpcOptions& options() const { return options_; }

  /// Objective f(w), its gradient, the constraints g(w) (rows 2(i-1): delta_i - s, rows
  /// 2(i-1)+1: delta_i + s) and J_g_w; any output may be null.
  void evaluate(const VecX& w, double* f, VecX* grad_f, VecX* g, MatX* J_g_w) const {
    const int n = numVariables();
    const double s = w(slackIndex());
    // J_z_w: d z_i / d w, carried forward through the RK4 sensitivities.
    Eigen::Matrix<double, kNz, Eigen::Dynamic> J_z_w =
        Eigen::Matrix<double, kNz, Eigen::Dynamic>::Zero(kNz, n);
    AugVec z = sample_.z0, z_next;
    MatZZ A;
    MatZU B;
    double cost = 0.0;
    if (grad_f) grad_f->setZero(n);
    if (g) g->setZero(numConstraints());
    if (J_g_w) J_g_w->setZero(numConstraints(), n);
    for (int i = 0; i <= N_; ++i) {
      const bool terminal = i == N_;
      const double wx = terminal ? options_.terminal_weight_x : options_.weight_x;
      const double wy = terminal ? options_.terminal_weight_y : options_.weight_y;
      const double ex = z(Ix::x) - sample_.ref_xy(0, i);
      const double ey = z(Ix::y) - sample_.ref_xy(1, i);
      const double f_lat = options_.lateral_weight_factor;
      if (f_lat == 1.0) {
        cost += wx * ex * ex + wy * ey * ey;
        if (grad_f) {
          grad_f->noalias() += wx * ex * J_z_w.row(Ix::x).transpose();
          grad_f->noalias() += wy * ey * J_z_w.row(Ix::y).transpose();
        }
      } else {
        const double c = std::cos(sample_.ref_heading(i)), sn = std::sin(sample_.ref_heading(i));
        const double along = c * ex + sn * ey, lateral = -sn * ex + c * ey;
        cost += wx * along * along + f_lat * wx * lateral * lateral;
        if (grad_f) {
          const double gx = wx * along * c - f_lat * wx * lateral * sn;
          const double gy = wx * along * sn + f_lat * wx * lateral * c;
          grad_f->noalias() += gx * J_z_w.row(Ix::x).transpose();
          grad_f->noalias() += gy * J_z_w.row(Ix::y).transpose();
        }
      }
      if (i > 0) {
        const double delta = z(Ix::delta);
        if (g) {
          (*g)(2 * (i - 1)) = delta - s;
          (*g)(2 * (i - 1) + 1) = delta + s;
        }
        if (J_g_w) {
          J_g_w->row(2 * (i - 1)) = J_z_w.row(Ix::delta);
          J_g_w->row(2 * (i - 1) + 1) = J_z_w.row(Ix::delta);
          (*J_g_w)(2 * (i - 1), slackIndex()) = -1.0;
          (*J_g_w)(2 * (i - 1) + 1, slackIndex()) = 1.0;
        }
      }
      if (terminal) break;
      const ControlVec u = w.segment<kNu>(kNu * i);
      const double e1 = u(Ix::u1) - sample_.u1_hat_mps, e2 = u(Ix::u2);
      cost += options_.weight_u1 * e1 * e1 + options_.weight_u2 * e2 * e2;
      if (grad_f) {
        (*grad_f)(kNu * i + Ix::u1) += options_.weight_u1 * e1;
        (*grad_f)(kNu * i + Ix::u2) += options_.weight_u2 * e2;
      }
      if (grad_f || J_g_w) {
        F_.integrate(z, u, z_next, A, B);
        J_z_w = A * J_z_w;
        J_z_w.middleCols<kNu>(kNu * i) += B;
      } else {
        z_next = F_.integrate(z, u);
      }
      z = z_next;
    }
    if (f) *f = 0.5 * cost + options_.soft_penalty * s + 0.5 * options_.slack_weight * s * s;
    if (grad_f) (*grad_f)(slackIndex()) += options_.soft_penalty + options_.slack_weight * s;
  }

  /// The objective with the smallest feasible slack for the controls u (the program reduced to
  /// the controls): what Nmpc::simulatedCost states, computed independently.
  double reducedCost(const std::vector<ControlVec>& u) const {
    VecX w = stack(u, 0.0);
    VecX g;
    evaluate(w, nullptr, nullptr, &g, nullptr);
    double s = 0.0;
    for (int i = 0; i < N_; ++i) s = std::max(s, std::abs(g(2 * i)) - options_.steer_angle_max_rad);
    w(slackIndex()) = s;
    double f = 0.0;
    evaluate(w, &f, nullptr, nullptr, nullptr);
    return f;
  }

  /// Steering angles delta_1..delta_N along the controls in w.
  VecX steeringAngles(const VecX& w) const {
    VecX g;
    VecX w0 = w;
    w0(slackIndex()) = 0.0;
    evaluate(w0, nullptr, nullptr, &g, nullptr);
    VecX delta(N_);
    for (int i = 0; i < N_; ++i) delta(i) = g(2 * i);
    return delta;
  }

  VecX stack(const std::vector<ControlVec>& u, double s) const {
    VecX w(numVariables());
    for (int i = 0; i < N_; ++i) w.segment<kNu>(kNu * i) = u[i];
    w(slackIndex()) = s;
    return w;
  }

  std::vector<ControlVec> controls(const VecX& w) const {
    std::vector<ControlVec> u(N_);
    for (int i = 0; i < N_; ++i) u[i] = w.segment<kNu>(kNu * i);
    return u;
  }

 private:
  NmpcOptions options_;
  int N_;
  ocp::Rk4Sensitivity<KinematicModel> F_;
  Sample sample_;
};

// ---------------------------------------------------------------------------------------------
// The program as an Ipopt TNLP.
//
// Hessian choice: the exact Lagrangian Hessian needs second-order RK4 sensitivities, which nothing
// in the project provides (and writing them only for the oracle would add an untested layer). We
// give Ipopt central differences of the exact Lagrangian gradient instead (step ~ eps^(1/3), error
// ~1e-10 relative). The Hessian only shapes Ipopt's steps; its optimality test uses the exact
// gradient and constraint Jacobian, so a Hessian error cannot move the optimum Ipopt reports, it
// can only slow convergence. With it Ipopt reaches tol = 1e-10 in 6-13 iterations on the cases
// below. The test also solves each case with Ipopt's limited-memory BFGS (17-27 iterations) and
// requires the same optimum: the oracle's answer does not depend on the Hessian it was given.

class IpoptShootingNlp : public Ipopt::TNLP {
 public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  IpoptShootingNlp(const ShootingProgram& program, const VecX& start)
      : program_(program), start_(start), solution_(start) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = program_.numVariables();
    m = program_.numConstraints();
    nnz_jac_g = n * m;            // dense: the program is tiny (31 x 30)
    nnz_h_lag = n * (n + 1) / 2;  // dense lower triangle
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const NmpcOptions& o = program_.options();
    for (int i = 0; i < program_.horizon(); ++i) {
      x_l[kNu * i + Ix::u1] = o.speed_min_mps;
      x_u[kNu * i + Ix::u1] = o.speed_max_mps;
      x_l[kNu * i + Ix::u2] = -o.steer_rate_max_radps;
      x_u[kNu * i + Ix::u2] = o.steer_rate_max_radps;
    }
    x_l[n - 1] = 0.0;
    x_u[n - 1] = kIpoptInf;
    for (int k = 0; k < m; k += 2) {
      g_l[k] = -kIpoptInf;  // delta_i - s <= delta_max
      g_u[k] = o.steer_angle_max_rad;
      g_l[k + 1] = -o.steer_angle_max_rad;  // delta_i + s >= -delta_max
      g_u[k + 1] = kIpoptInf;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    Eigen::Map<VecX>(x, n) = start_;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    program_.evaluate(Eigen::Map<const VecX>(x, n), &obj_value, nullptr, nullptr, nullptr);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    VecX grad;
    program_.evaluate(Eigen::Map<const VecX>(x, n), nullptr, &grad, nullptr, nullptr);
    Eigen::Map<VecX>(grad_f, n) = grad;
    return grad.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    VecX gv;
    program_.evaluate(Eigen::Map<const VecX>(x, n), nullptr, nullptr, &gv, nullptr);
    Eigen::Map<VecX>(g, m) = gv;
    return gv.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (int r = 0, k = 0; r < m; ++r)
        for (int c = 0; c < n; ++c, ++k) {
          iRow[k] = r;
          jCol[k] = c;
        }
      return true;
    }
    MatX J;
    program_.evaluate(Eigen::Map<const VecX>(x, n), nullptr, nullptr, nullptr, &J);
    for (int r = 0, k = 0; r < m; ++r)
      for (int c = 0; c < n; ++c, ++k) values[k] = J(r, c);
    return J.allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda,
              bool, Index, Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (int r = 0, k = 0; r < n; ++r)
        for (int c = 0; c <= r; ++c, ++k) {
          iRow[k] = r;
          jCol[k] = c;
        }
      return true;
    }
    const Eigen::Map<const VecX> lam(lambda, m);
    auto lagrangianGradient = [&](const VecX& w) {
      VecX grad;
      MatX J;
      program_.evaluate(w, nullptr, &grad, nullptr, &J);
      return VecX(obj_factor * grad + J.transpose() * lam);
    };
    MatX H(n, n);
    VecX w = Eigen::Map<const VecX>(x, n);
    for (int c = 0; c < n; ++c) {
      const double h = kFdStep * std::max(1.0, std::abs(w(c)));
      const double wc = w(c);
      w(c) = wc + h;
      const VecX plus = lagrangianGradient(w);
      w(c) = wc - h;
      const VecX minus = lagrangianGradient(w);
      w(c) = wc;
      H.col(c) = (plus - minus) / (2.0 * h);
    }
    for (int r = 0, k = 0; r < n; ++r)
      for (int c = 0; c <= r; ++c, ++k) values[k] = 0.5 * (H(r, c) + H(c, r));
    return H.allFinite();
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    solution_ = Eigen::Map<const VecX>(x, n);
    objective_ = obj_value;
  }

  Ipopt::SolverReturn status() const { return status_; }
  const VecX& solution() const { return solution_; }
  double objective() const { return objective_; }

 private:
  static constexpr double kIpoptInf = 1e20;  // beyond nlp_{lower,upper}_bound_inf (1e19)
  static constexpr double kFdStep = 6e-6;    // ~ eps^(1/3), relative to max(1, |w_j|)

  const ShootingProgram& program_;
  VecX start_;
  VecX solution_;
  double objective_ = 0.0;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
};

struct OracleSolution {
  bool ok = false;
  std::string message;
  VecX w;
  double cost = 0.0;
  int iterations = 0;
};

enum class Hessian { kFiniteDifference, kLimitedMemory };

OracleSolution solveWithIpopt(const ShootingProgram& program, const VecX& start,
                              Hessian hessian = Hessian::kFiniteDifference) {
  OracleSolution out;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  const auto opts = app->Options();
  bool set = opts->SetNumericValue("tol", kIpoptTol);
  set &= opts->SetNumericValue("dual_inf_tol", kIpoptTol);
  set &= opts->SetNumericValue("constr_viol_tol", kIpoptTol);
  set &= opts->SetNumericValue("compl_inf_tol", kIpoptTol);
  set &= opts->SetNumericValue("bound_relax_factor", 0.0);
  set &= opts->SetStringValue("honor_original_bounds", "yes");
  set &= opts->SetStringValue("nlp_scaling_method", "none");
  set &= opts->SetStringValue("mu_strategy", "adaptive");
  set &= opts->SetStringValue("hessian_approximation",
                              hessian == Hessian::kFiniteDifference ? "exact" : "limited-memory");
  set &= opts->SetIntegerValue("max_iter", 1000);
  set &= opts->SetIntegerValue("print_level", 0);
  set &= opts->SetStringValue("sb", "yes");
  if (!set) {
    out.message = "an Ipopt option was rejected";
    return out;
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.message = "Ipopt failed to initialize";
    return out;
  }
  auto* nlp = new IpoptShootingNlp(program, start);
  const Ipopt::SmartPtr<Ipopt::TNLP> owner(nlp);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(owner);
  out.ok = status == Ipopt::Solve_Succeeded;
  out.message = "Ipopt status " + std::to_string(static_cast<int>(status));
  out.w = nlp->solution();
  out.cost = nlp->objective();
  out.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : -1;
  return out;
}

/// The Nmpc's cold start (Nmpc::initialize): every control (u1_hat, 0), inside the speed bounds.
VecX coldStart(const ShootingProgram& program, double u1_hat_mps) {
  const NmpcOptions& o = program.options();
  const double u1 = std::clamp(u1_hat_mps, o.speed_min_mps, o.speed_max_mps);
  return program.stack(std::vector<ControlVec>(o.horizon, ControlVec(u1, 0.0)), 0.0);
}

double maxControlDifference(const std::vector<ControlVec>& a, const std::vector<ControlVec>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return d;
}

// ---------------------------------------------------------------------------------------------
// The cases: analytic references, initial states, parameters.

using ReferenceFn = std::function<Eigen::Vector2d(double t_s)>;

/// Along +x at speed v, through the origin at t = 0.
ReferenceFn straightLine(double speed_mps) {
  return [speed_mps](double t) { return Eigen::Vector2d(speed_mps * t, 0.0); };
}

/// Counter-clockwise circle of radius R through the origin with heading +x at t = 0.
ReferenceFn circleArc(double radius_m, double speed_mps) {
  return [radius_m, speed_mps](double t) {
    const double a = speed_mps * t / radius_m;
    return Eigen::Vector2d(radius_m * std::sin(a), radius_m * (1.0 - std::cos(a)));
  };
}

/// A fixed point: the vehicle is asked to stay at (or go back to) it.
ReferenceFn standStill(double x_m, double y_m) {
  return [x_m, y_m](double) { return Eigen::Vector2d(x_m, y_m); };
}

enum class ActiveSet { kAny, kSteeringAngleBound, kSlackPositive, kSpeedLowerBound };

struct OracleCase {
  std::string name;
  StateVec x0;
  ParamVec p0;
  double u1_hat_mps;
  ReferenceFn reference;
  ActiveSet active;  ///< what the Ipopt optimum must show, so the case tests what it says
  double rti_control_tol = kRtiControlTol;  ///< sanity bound of one real-time iteration
};

// gtest prints a case by its name.
void PrintTo(const OracleCase& c, std::ostream* os) { *os << c.name; }

Sample makeSample(const OracleCase& c, const AugVec& z0, double u1_hat_mps, double t_s,
                  const NmpcOptions& o) {
  Sample s;
  s.z0 = z0;
  s.u1_hat_mps = u1_hat_mps;
  s.ref_xy.resize(2, o.horizon + 1);
  s.ref_heading.resize(o.horizon + 1);
  for (int i = 0; i <= o.horizon; ++i) {
    const double t = t_s + i * o.sample_period_s, h = 1e-6;
    s.ref_xy.col(i) = c.reference(t);
    const Eigen::Vector2d d = c.reference(t + h) - c.reference(t - h);  // 0 for a fixed point
    s.ref_heading(i) = std::atan2(d.y(), d.x());
  }
  return s;
}

std::vector<OracleCase> oracleCases() {
  return {
      {"StraightWithLateralOffsetAndHeadingError", StateVec(0.0, -0.8, 15 * kDeg, 0.0),
       ParamVec::Ones(), 1.5, straightLine(1.5), ActiveSet::kAny},
      {"CircleArc", StateVec(0.3, -0.4, 5 * kDeg, 0.0), ParamVec::Ones(), 1.5, circleArc(8.0, 1.5),
       ActiveSet::kAny},
      // tan(delta) = l / R = 1.4 / 1.6 asks for 41 deg of steering: the 35 deg bound holds.
      {"TightArcHitsSteeringAngleBound", StateVec(0.0, 0.0, 0.0, 25 * kDeg), ParamVec::Ones(), 1.5,
       circleArc(1.6, 1.5), ActiveSet::kSteeringAngleBound},
      // The estimate starts 10 deg beyond the bound; at 7 deg per sample the slack must open.
      // The next sample starts at 38 deg, so its slack closes: the program changes by more than
      // one Gauss–Newton step follows (measured: shifted guess 0.53 away, one RTI 0.11).
      {"SteeringEstimateBeyondBound", StateVec(0.0, 0.0, 0.0, 45 * kDeg), ParamVec::Ones(), 1.5,
       straightLine(1.5), ActiveSet::kSlackPositive, 0.15},
      {"SlipKappa09Mu08OnArc", StateVec(0.0, 0.5, -10 * kDeg, 0.0), ParamVec(0.9, 0.8), 1.5,
       circleArc(10.0, 1.5), ActiveSet::kAny},
      {"LowSpeedStart", StateVec(0.0, 0.4, -10 * kDeg, 0.0), ParamVec::Ones(), 0.2,
       straightLine(1.5), ActiveSet::kAny},
      // The reference point is behind the vehicle: it would like to reverse, u1 >= 0 holds.
      {"ReferenceBehindHitsSpeedLowerBound", StateVec(0.0, 0.0, 0.0, 0.0), ParamVec::Ones(), 0.1,
       standStill(-1.0, 0.2), ActiveSet::kSpeedLowerBound},
  };
}

void expectActiveSet(const OracleCase& c, const ShootingProgram& program, const VecX& w) {
  const NmpcOptions& o = program.options();
  const VecX delta = program.steeringAngles(w);
  const double s = w(program.slackIndex());
  switch (c.active) {
    case ActiveSet::kAny:
      break;
    case ActiveSet::kSteeringAngleBound:
      EXPECT_NEAR(delta.cwiseAbs().maxCoeff(), o.steer_angle_max_rad, kActiveTol);
      EXPECT_LT(s, kActiveTol);
      break;
    case ActiveSet::kSlackPositive:
      EXPECT_GT(s, 1 * kDeg);
      EXPECT_NEAR(delta.cwiseAbs().maxCoeff(), o.steer_angle_max_rad + s, kActiveTol);
      break;
    case ActiveSet::kSpeedLowerBound: {
      double u1_min = o.speed_max_mps;
      for (int i = 0; i < program.horizon(); ++i) u1_min = std::min(u1_min, w(kNu * i + Ix::u1));
      EXPECT_NEAR(u1_min, o.speed_min_mps, kActiveTol);
      break;
    }
  }
}

struct Comparison {
  double control_diff = 0.0;
  double cost_rel_diff = 0.0;
};

// ---------------------------------------------------------------------------------------------

TEST(NmpcOracle, ShootingProgramDerivativesMatchFiniteDifferences) {
  const KinematicModel model;
  const NmpcOptions options;
  const OracleCase c = oracleCases()[4];  // slip and curvature: every term of the model matters
  const Sample sample = makeSample(c, augment(c.x0, c.p0), c.u1_hat_mps, 0.0, options);
  const ShootingProgram program(model, options, sample);
  const int n = program.numVariables();
  VecX w(n);
  for (int i = 0; i < options.horizon; ++i) {
    w(kNu * i + Ix::u1) = 1.2 + 0.05 * std::sin(1.3 * i);
    w(kNu * i + Ix::u2) = 0.3 * std::cos(0.7 * i);
  }
  w(program.slackIndex()) = 0.01;
  double f;
  VecX grad, g;
  MatX J;
  program.evaluate(w, &f, &grad, &g, &J);
  VecX grad_fd(n);
  MatX J_fd(program.numConstraints(), n);
  constexpr double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    VecX wp = w, wm = w;
    wp(j) += h;
    wm(j) -= h;
    double fp, fm;
    VecX gp, gm;
    program.evaluate(wp, &fp, nullptr, &gp, nullptr);
    program.evaluate(wm, &fm, nullptr, &gm, nullptr);
    grad_fd(j) = (fp - fm) / (2 * h);
    J_fd.col(j) = (gp - gm) / (2 * h);
  }
  constexpr double kFdTol = 1e-7;  // relative to the largest entry
  const double grad_err = (grad - grad_fd).cwiseAbs().maxCoeff() / grad.cwiseAbs().maxCoeff();
  const double jac_err = (J - J_fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff();
  std::printf("[oracle] gradient vs FD: %.2e, constraint Jacobian vs FD: %.2e (relative)\n",
              grad_err, jac_err);
  EXPECT_LT(grad_err, kFdTol);
  EXPECT_LT(jac_err, kFdTol);
}

class NmpcOracleCase : public ::testing::TestWithParam<OracleCase> {
 protected:
  /// Nmpc::solveToConvergence on the sample from the Nmpc's usual start (u1_hat, 0), and the
  /// Ipopt optimum from the same start; both compared.
  Comparison compare(Nmpc& nmpc, const ShootingProgram& program, const Sample& sample,
                     std::vector<ControlVec>* ipopt_controls) {
    nmpc.initialize(sample.z0, sample.u1_hat_mps);
    nmpc.references() = sample.ref_xy;
    nmpc.referenceHeadings() = sample.ref_heading;
    const int gn_iterations = nmpc.solveToConvergence(
        sample.z0, sample.u1_hat_mps, kGaussNewtonMaxIterations, kGaussNewtonStepTol);
    EXPECT_GE(gn_iterations, 0) << "Gauss–Newton did not converge";

    const OracleSolution ipopt = solveWithIpopt(program, coldStart(program, sample.u1_hat_mps));
    EXPECT_TRUE(ipopt.ok) << ipopt.message;
    *ipopt_controls = program.controls(ipopt.w);
    expectActiveSet(GetParam(), program, ipopt.w);

    const std::vector<ControlVec>& u_gn = nmpc.controls();
    const double cost_gn = nmpc.simulatedCost(sample.z0, sample.u1_hat_mps, u_gn);
    // The Nmpc's own cost statement against the oracle's, on the same controls.
    EXPECT_NEAR(cost_gn, program.reducedCost(u_gn), kCostRelTol * std::abs(cost_gn));

    Comparison cmp;
    cmp.control_diff = maxControlDifference(u_gn, *ipopt_controls);
    cmp.cost_rel_diff = std::abs(cost_gn - ipopt.cost) / std::abs(ipopt.cost);
    std::printf(
        "[oracle] %-42s GN %3d it, Ipopt %3d it | cost %.10f | max |du| %.2e | rel dJ %.2e | "
        "slack %.2e\n",
        GetParam().name.c_str(), gn_iterations, ipopt.iterations, ipopt.cost, cmp.control_diff,
        cmp.cost_rel_diff, ipopt.w(program.slackIndex()));
    return cmp;
  }

  /// Nmpc::solveToConvergence reaches the Ipopt optimum of the sample at t = 0 under `options`;
  /// returns the oracle's optimal controls.
  std::vector<ControlVec> expectGaussNewtonReachesTheIpoptOptimum(const NmpcOptions& options) {
    const OracleCase& c = GetParam();
    const KinematicModel model;
    Nmpc nmpc(model, options);
    const Sample sample = makeSample(c, augment(c.x0, c.p0), c.u1_hat_mps, 0.0, options);
    const ShootingProgram program(model, options, sample);
    std::vector<ControlVec> u_ipopt;
    const Comparison cmp = compare(nmpc, program, sample, &u_ipopt);
    EXPECT_LT(cmp.control_diff, kControlTol);
    EXPECT_LT(cmp.cost_rel_diff, kCostRelTol);
    return u_ipopt;
  }
};

// The path frame's weights (nmpc.lateral_weight_factor): the Nmpc's turned residual rows and its
// simulated cost state the same program as the oracle's rotated errors.
TEST_P(NmpcOracleCase, GaussNewtonReachesTheIpoptOptimumWithPathFrameWeights) {
  NmpcOptions options;
  options.lateral_weight_factor = 6.0;
  expectGaussNewtonReachesTheIpoptOptimum(options);
}

TEST_P(NmpcOracleCase, GaussNewtonReachesTheIpoptOptimum) {
  const OracleCase& c = GetParam();
  const NmpcOptions options;
  const std::vector<ControlVec> u_ipopt = expectGaussNewtonReachesTheIpoptOptimum(options);
  const Sample sample = makeSample(c, augment(c.x0, c.p0), c.u1_hat_mps, 0.0, options);
  const KinematicModel model;
  const ShootingProgram program(model, options, sample);

  // The oracle against itself: limited-memory BFGS instead of the finite-difference Hessian.
  const OracleSolution lbfgs =
      solveWithIpopt(program, coldStart(program, c.u1_hat_mps), Hessian::kLimitedMemory);
  ASSERT_TRUE(lbfgs.ok) << lbfgs.message;
  const double lbfgs_diff = maxControlDifference(program.controls(lbfgs.w), u_ipopt);
  std::printf("[oracle] %-42s Ipopt L-BFGS %3d it | max |du| vs FD Hessian %.2e\n", c.name.c_str(),
              lbfgs.iterations, lbfgs_diff);
  EXPECT_LT(lbfgs_diff, kControlTol);
}

// Sample k is solved to convergence; the plant (the same model, pushed by a small disturbance the
// NMPC does not know) moves on by the first control; at sample k+1 one real-time iteration
// (prepare from the shifted plan, feedback with the new state) is compared with the Ipopt optimum
// of sample k+1.
TEST_P(NmpcOracleCase, OneRealTimeIterationFromTheShiftedGuessIsCloseToTheOptimum) {
  const OracleCase& c = GetParam();
  const KinematicModel model;
  const NmpcOptions options;
  Nmpc nmpc(model, options);
  const Sample sample0 = makeSample(c, augment(c.x0, c.p0), c.u1_hat_mps, 0.0, options);
  const ShootingProgram program0(model, options, sample0);
  std::vector<ControlVec> u_ipopt0;
  compare(nmpc, program0, sample0, &u_ipopt0);

  const ocp::Rk4Sensitivity<KinematicModel> plant(model, options.sample_period_s,
                                                  options.integrator_steps);
  const ControlVec u_applied = nmpc.controls()[0];
  AugVec z1 = plant.integrate(sample0.z0, u_applied);
  z1(Ix::y) += 0.05;           // [m]
  z1(Ix::beta) += 1.0 * kDeg;  // [rad]
  const double u1_hat1 = u_applied(Ix::u1);
  const Sample sample1 = makeSample(c, z1, u1_hat1, options.sample_period_s, options);
  const ShootingProgram program1(model, options, sample1);

  nmpc.references() = sample1.ref_xy;
  nmpc.referenceHeadings() = sample1.ref_heading;
  nmpc.prepare(true);
  const std::vector<ControlVec> u_guess = nmpc.controls();
  nmpc.feedback(z1, u1_hat1);
  ASSERT_FALSE(nmpc.stats().fallback);
  const std::vector<ControlVec> u_rti = nmpc.controls();

  // Ipopt starts from its own previous optimum, shifted by one interval.
  std::vector<ControlVec> u_shifted(u_ipopt0.begin() + 1, u_ipopt0.end());
  u_shifted.push_back(u_ipopt0.back());
  const OracleSolution ipopt1 = solveWithIpopt(program1, program1.stack(u_shifted, 0.0));
  ASSERT_TRUE(ipopt1.ok) << ipopt1.message;
  const std::vector<ControlVec> u_opt = program1.controls(ipopt1.w);
  const double guess_diff = maxControlDifference(u_guess, u_opt);
  const double rti_diff = maxControlDifference(u_rti, u_opt);
  const double rti_first = (u_rti[0] - u_opt[0]).cwiseAbs().maxCoeff();
  const double cost_rti = program1.reducedCost(u_rti);
  std::printf(
      "[rti]    %-42s max |du|: shifted guess %.2e, one RTI %.2e (first control %.2e) | "
      "cost rel excess %.2e\n",
      c.name.c_str(), guess_diff, rti_diff, rti_first, (cost_rti - ipopt1.cost) / ipopt1.cost);
  EXPECT_LT(rti_diff, c.rti_control_tol);
  if (guess_diff > kControlTol) {
    EXPECT_LT(rti_diff, kRtiContraction * guess_diff);
  }
  EXPECT_GE(cost_rti, ipopt1.cost * (1.0 - kCostRelTol));  // the oracle's optimum is the lower
}

INSTANTIATE_TEST_SUITE_P(Cases, NmpcOracleCase, ::testing::ValuesIn(oracleCases()),
                         [](const ::testing::TestParamInfo<OracleCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace ft
