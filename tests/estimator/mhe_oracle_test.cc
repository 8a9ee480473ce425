// The oracle (docs/design.md, section 6): Ipopt solves the MHE's nonlinear program of a recorded
// window — the same RK4 discretization with the same steps, the same cost, the same bounds —
// written here independently of the solver (single shooting over (z_0, u_0..u_{n-1}), exact
// gradient by forward sensitivities, the Hessian by central differences of that gradient). Our
// Gauss–Newton iterated to convergence must reach the same optimum, and one real-time iteration
// from the shifted guess must be close to it.

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "estimator/mhe_estimator.h"
#include "tests/estimator/estimator_test_util.h"

namespace ft {
namespace {

using test::kTs;

constexpr double kIpoptTol = 1e-10;
// Gauss–Newton to convergence against Ipopt: variables, and the objective relative.
constexpr double kSameOptimumTol = 1e-7;
constexpr double kSameCostTol = 1e-9;

struct Solution {
  AugVec z0 = AugVec::Zero();
  std::vector<ControlVec> u;
  double cost = 0.0;
};

// The window's NLP: weights from the options, prior and data from the MheWindow.
class MheNlp : public Ipopt::TNLP {
 public:
  MheNlp(const KinematicModel& model, const MheOptions& opt, const MheWindow& win,
         const Solution& start)
      : F_(model, opt.sample_period_s, opt.integrator_steps),
        model_(model),
        win_(win),
        start_(start),
        n_(win.intervals),
        nv_(kNz + kNu * win.intervals) {
    wy_ << 1.0 / opt.gps_sigma_m, 1.0 / opt.gps_sigma_m, 1.0 / opt.steer_angle_sigma_rad;
    wu_ << 1.0 / opt.wheel_speed_sigma_mps, 1.0 / opt.steer_rate_sigma_radps;
  }

  Solution solution;

  // Cost and its gradient at v = (z0, u).
  double cost(const double* v, Eigen::VectorXd* grad) const {
    AugVec z = Eigen::Map<const AugVec>(v);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(kNz, nv_);  // dz_j / dv
    S.leftCols<kNz>().setIdentity();
    const AugVec rp = win_.prior_root * (z - win_.z_prior);
    double f = rp.squaredNorm();
    if (grad) {
      grad->setZero(nv_);
      grad->head<kNz>() = 2.0 * win_.prior_root.transpose() * rp;
    }
    for (int j = 0; j <= n_; ++j) {
      Vec3 h;
      MatYZ Jh;
      model_.hStateWithJacobian(z, h, Jh);
      Vec3 w = wy_;
      if (!win_.gps_valid[j]) w(0) = w(1) = 0.0;
      const Vec3 r = w.cwiseProduct(h - win_.y_state[j]);
      f += r.squaredNorm();
      if (grad) *grad += 2.0 * S.transpose() * (Jh.transpose() * w.cwiseProduct(r));
      if (j == n_) break;
      const ControlVec u(v[kNz + kNu * j], v[kNz + kNu * j + 1]);
      const ControlVec q = wu_.cwiseProduct(u - win_.y_input[j]);
      f += q.squaredNorm();
      if (grad) grad->segment<kNu>(kNz + kNu * j) += 2.0 * wu_.cwiseProduct(q);
      AugVec zn;
      MatZZ A;
      MatZU B;
      F_.integrate(z, u, zn, A, B);
      S = (A * S).eval();
      S.middleCols<kNu>(kNz + kNu * j) += B;
      z = zn;
    }
    return f;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nv_;
    m = 0;
    nnz_jac = 0;
    nnz_h = nv_ * (nv_ + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, double* x_l, double* x_u, Ipopt::Index, double*,
                       double*) override {
    for (int i = 0; i < n; ++i) {
      x_l[i] = -2e19;
      x_u[i] = 2e19;
    }
    // In a GPS outage the MHE holds the first node's pose (Mhe::setBounds): so does the oracle.
    for (int i = Ix::x; i <= Ix::beta; ++i) {
      if (win_.pose_held) x_l[i] = x_u[i] = start_.z0(i);
    }
    for (int p = Ix::kappa; p <= Ix::mu; ++p) {
      if (win_.params_held) {
        x_l[p] = x_u[p] = start_.z0(p);
      } else {
        x_l[p] = win_.param_min;
        x_u[p] = win_.param_max;
      }
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, double* x, bool, double*, double*, Ipopt::Index, bool,
                          double*) override {
    for (int i = 0; i < kNz; ++i) x[i] = start_.z0(i);
    for (int j = 0; j < n_; ++j)
      for (int r = 0; r < kNu; ++r) x[kNz + kNu * j + r] = start_.u[j](r);
    // Strictly inside the bounds, as an interior-point method needs.
    for (int p = Ix::kappa; p <= Ix::mu; ++p)
      if (!win_.params_held) x[p] = std::clamp(x[p], win_.param_min + 1e-3, win_.param_max - 1e-3);
    return true;
  }
  bool eval_f(Ipopt::Index, const double* x, bool, double& f) override {
    f = cost(x, nullptr);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const double* x, bool, double* g) override {
    Eigen::VectorXd grad;
    cost(x, &grad);
    for (int i = 0; i < n; ++i) g[i] = grad(i);
    return true;
  }
  bool eval_g(Ipopt::Index, const double*, bool, Ipopt::Index, double*) override { return true; }
  bool eval_jac_g(Ipopt::Index, const double*, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index*,
                  Ipopt::Index*, double*) override {
    return true;
  }
  bool eval_h(Ipopt::Index n, const double* x, bool, double obj_factor, Ipopt::Index, const double*,
              bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol, double* values) override {
    if (!values) {
      int k = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j) {
          iRow[k] = i;
          jCol[k] = j;
          ++k;
        }
      return true;
    }
    // Central differences of the exact gradient, symmetrized.
    Eigen::MatrixXd H(n, n);
    std::vector<double> xp(x, x + n);
    Eigen::VectorXd gp, gm;
    for (int j = 0; j < n; ++j) {
      const double h = 1e-5 * std::max(1.0, std::abs(x[j]));
      xp[j] = x[j] + h;
      cost(xp.data(), &gp);
      xp[j] = x[j] - h;
      cost(xp.data(), &gm);
      xp[j] = x[j];
      H.col(j) = (gp - gm) / (2.0 * h);
    }
    H = 0.5 * (H + H.transpose()).eval();
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) values[k++] = obj_factor * H(i, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const double* x, const double*,
                         const double*, Ipopt::Index, const double*, const double*, double f,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution.z0 = Eigen::Map<const AugVec>(x);
    solution.u.assign(n_, ControlVec::Zero());
    for (int j = 0; j < n_; ++j) solution.u[j] = ControlVec(x[kNz + kNu * j], x[kNz + kNu * j + 1]);
    solution.cost = f;
  }

 private:
  Mhe::Integrator F_;
  KinematicModel model_;
  MheWindow win_;
  Solution start_;
  int n_;
  int nv_;
  Vec3 wy_;
  ControlVec wu_;
};

Solution fromMhe(const Mhe& mhe, const MheWindow& win) {
  Solution s;
  s.z0 = mhe.states()[0];
  s.u.assign(mhe.controls().begin(), mhe.controls().begin() + win.intervals);
  s.cost = mhe.windowCost(win, s.z0, s.u);
  return s;
}

// Largest difference of the decision variables.
double distance(const Solution& a, const Solution& b) {
  double d = (a.z0 - b.z0).cwiseAbs().maxCoeff();
  for (std::size_t j = 0; j < a.u.size(); ++j)
    d = std::max(d, (a.u[j] - b.u[j]).cwiseAbs().maxCoeff());
  return d;
}

// Newest node of a solution, by simulation.
AugVec newestNode(const KinematicModel& model, const MheOptions& opt, const Solution& s) {
  const Mhe::Integrator F(model, opt.sample_period_s, opt.integrator_steps);
  AugVec z = s.z0;
  for (const ControlVec& u : s.u) z = F.integrate(z, u);
  return z;
}

void checkRecordedWindow(double kappa, double mu, int sample, bool damped,
                         bool expect_upper_bound_active = false) {
  const KinematicModel model;
  MheOptions opt;
  // Undamped: the plain Gauss–Newton real-time iteration; damped: the default LM term on p.
  if (!damped) opt.levenberg_marquardt_params = opt.levenberg_marquardt;
  MheEstimator est(model, opt, false);
  KinematicPlantOptions plant;
  plant.kappa = kappa;
  plant.mu = mu;
  KinematicPlant p(plant, StateVec(0, 0, 0.3, 0), 5);
  Mhe shifted = est.mhe();
  for (int k = 0; k <= sample; ++k) {
    const Measurement y = p.sample();
    if (k == sample) shifted = est.mhe();  // the prepared, shifted guess
    est.estimate(y);
    if (k == sample) break;
    const Command cmd = test::patternCommand(test::weave, k * kTs, 1.5);
    est.prepare(cmd);
    p.actuate(cmd);
    for (int i = 0; i < 200; ++i) p.step(1e-3);
  }
  Mhe rti = est.mhe();
  rti.applyStep();
  const MheWindow win = rti.window();
  ASSERT_EQ(win.intervals, opt.horizon);
  const Solution guess = fromMhe(shifted, win);
  const Solution one_rti = fromMhe(rti, win);

  // Ipopt starts from the real-time iteration (its own Newton steps take it from there).
  Ipopt::SmartPtr<MheNlp> nlp = new MheNlp(model, opt, win, one_rti);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", kIpoptTol);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("nlp_scaling_method", "none");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetIntegerValue("max_iter", 500);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("acceptable_tol", kIpoptTol);
  ASSERT_EQ(app->Initialize(), Ipopt::Solve_Succeeded);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  // Ipopt may end on "solved to acceptable level" (acceptable_tol is the same 1e-10) or "search
  // direction becomes too small" at the tolerance. With a bound active at the optimum and
  // bound_relax_factor 0 its monotone barrier sometimes cannot certify the complementarity within
  // max_iter although its iterate already agrees with Gauss–Newton to 1e-11; there the agreement
  // below is the judge.
  const bool certified = status == Ipopt::Solve_Succeeded ||
                         status == Ipopt::Solved_To_Acceptable_Level ||
                         status == Ipopt::Search_Direction_Becomes_Too_Small;
  const AugVec& z_opt = nlp->solution.z0;
  const bool bound_active = (z_opt.tail<kNp>().array() > win.param_max - 1e-8).any() ||
                            (z_opt.tail<kNp>().array() < win.param_min + 1e-8).any();
  EXPECT_TRUE(certified || bound_active) << "Ipopt status " << status;
  if (expect_upper_bound_active) {
    EXPECT_TRUE((z_opt.tail<kNp>().array() > win.param_max - 1e-8).any())
        << "no parameter on its upper bound: kappa " << z_opt(Ix::kappa) << ", mu "
        << z_opt(Ix::mu);
  }
  const Solution ipopt = nlp->solution;

  Mhe gn_solver = est.mhe();
  const int iterations = gn_solver.solveToConvergence(200, 1e-10);
  ASSERT_GE(iterations, 0) << "Gauss–Newton did not converge";
  const Solution gn = fromMhe(gn_solver, win);

  const double d_gn = distance(gn, ipopt);
  const double c_gn = std::abs(gn.cost - ipopt.cost) / ipopt.cost;
  const AugVec zN_opt = newestNode(model, opt, ipopt), zN_rti = newestNode(model, opt, one_rti);
  const AugVec zN_guess = newestNode(model, opt, guess);
  std::printf(
      "%s, kappa %.2f mu %.2f, sample %d: Ipopt status %d cost %.9g (kappa %.6f mu %.6f); GN %d "
      "iterations, "
      "max |dv| %.2e, rel cost %.2e\n"
      "  one RTI from the shifted guess: max |dv| %.2e, newest node |dpos| %.2e m |dbeta| %.2e "
      "rad |dkappa| %.2e |dmu| %.2e, rel cost excess %.2e (shifted guess: |dpos| %.2e m, "
      "cost excess %.2e)\n",
      damped ? "p damped (default)" : "undamped", kappa, mu, sample, int(status), ipopt.cost,
      ipopt.z0(Ix::kappa), ipopt.z0(Ix::mu), iterations, d_gn, c_gn, distance(one_rti, ipopt),
      (zN_rti - zN_opt).head<2>().norm(), std::abs(zN_rti(Ix::beta) - zN_opt(Ix::beta)),
      std::abs(zN_rti(Ix::kappa) - zN_opt(Ix::kappa)), std::abs(zN_rti(Ix::mu) - zN_opt(Ix::mu)),
      (one_rti.cost - ipopt.cost) / ipopt.cost, (zN_guess - zN_opt).head<2>().norm(),
      (guess.cost - ipopt.cost) / ipopt.cost);
  EXPECT_LT(d_gn, kSameOptimumTol);
  EXPECT_LT(c_gn, kSameCostTol);
  // One real-time iteration from the shifted guess: the cost within 1 % of the optimum and at
  // least ten times closer than the guess; undamped, also the newest node within 1 cm and p within
  // 1e-2 (the default damping of p keeps p back on purpose where the window barely observes it).
  const double excess = (one_rti.cost - ipopt.cost) / ipopt.cost;
  EXPECT_LT(excess, 1e-2);
  EXPECT_LT(excess, 0.1 * (guess.cost - ipopt.cost) / ipopt.cost);
  EXPECT_GE(one_rti.cost, ipopt.cost * (1.0 - kSameCostTol));
  if (!damped) {
    EXPECT_LT((zN_rti - zN_opt).head<2>().norm(), 1e-2);
    EXPECT_LT((zN_rti - zN_opt).tail<kNp>().cwiseAbs().maxCoeff(), 1e-2);
  }
}

TEST(MheOracle, SlipWindowGaussNewtonReachesIpoptsOptimumAndOneRtiIsClose) {
  checkRecordedWindow(0.9, 0.8, 100, true);
  checkRecordedWindow(0.9, 0.8, 100, false);
}

TEST(MheOracle, NoSlipWindowWithTheUpperBoundActive) {
  checkRecordedWindow(1.0, 1.0, 125, true, true);
  checkRecordedWindow(1.0, 1.0, 120, false, true);
}

}  // namespace
}  // namespace ft
