#include "engine/ocp/qp_solver.h"

#include "engine/ocp/dispatched_kernels.h"
#include "engine/ocp/qp_kkt.h"
#include "engine/random.h"
#include "tests/engine/qp_test_problems.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>

#include <string>
#include "tests/support/counting_allocator.h"

namespace ft::ocp {
namespace {

using testing::BruteForceSolution;
using testing::QpFamily;
using testing::QpProblem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Every scaled KKT residual of a returned solution stays below this (qp_kkt.h's scales).
constexpr double kKktTol = 1e-8;
/// Analytic cases: absolute error of x and y.
constexpr double kAnalyticTol = 1e-12;
/// Distance of (x, y) to the constructed solution, relative to ||(x*, y*)||_inf, per unit of the
/// condition number of the working set's KKT matrix (activeKktConditionNumber); brute force: of
/// x, relative to max(1, ||x_ref||), per unit of cond(H).
constexpr double kSolutionTolPerCond = 1e-13;
/// Objective against the constructed solution or brute force, relative to |1/2 x'Hx| + |g'x|.
constexpr double kObjectiveTol = 1e-9;

/// Random problems per family (8 families: 1200 in all).
constexpr int kProblemsPerFamily = 150;
constexpr int kMaxN = 40;
constexpr int kMaxM = 40;
constexpr double kMaxLog10Cond = 8.0;
constexpr std::uint64_t kSeed = 20130601;

/// The random set has up to 80 constraints active at the solution, weakly active ones included;
/// the NMPC's default cap of 100 iterations is not what it tests.
QpOptions randomSetOptions() {
  QpOptions o;
  o.max_iterations = 1000;
  return o;
}

QpStatus solveProblem(DenseQpSolver& solver, const QpProblem& p) {
  const QpStatus f = solver.factorize(p.H);
  if (f != QpStatus::kOptimal) return f;
  return solver.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA);
}

KktResiduals residualsOf(const DenseQpSolver& solver, const QpProblem& p) {
  return kktResiduals(p.H, p.g, p.lb, p.ub, p.A, p.lbA, p.ubA, solver.x(), solver.y_bounds(),
                      solver.y_general());
}

double relativeObjectiveError(const QpProblem& p, const Eigen::VectorXd& x,
                              const Eigen::VectorXd& x_ref) {
  const double scale = std::max(0.5 * std::abs(x_ref.dot(p.H * x_ref)) + std::abs(p.g.dot(x_ref)),
                                std::numeric_limits<double>::min());
  return std::abs(p.objective(x) - p.objective(x_ref)) / scale;
}

/// cond_2 of the KKT matrix K = [H N; N' 0] of the working set the solver returned (N its
/// normals, linearly independent): (x, y) solve K (x, -y) = (-g, b), so a relative perturbation
/// eps of the data moves them by up to about eps * cond_2(K) * ||(x, y)||_2 relative to it.
double activeKktConditionNumber(const QpProblem& p, const DenseQpSolver& solver) {
  const int n = p.n();
  Eigen::MatrixXd N(n, 0);
  for (int c = 0; c < n + p.m(); ++c) {
    if (solver.activeSide(c) == 0) continue;
    N.conservativeResize(Eigen::NoChange, N.cols() + 1);
    N.col(N.cols() - 1) =
        c < n ? Eigen::VectorXd::Unit(n, c) : Eigen::VectorXd(p.A.row(c - n).transpose());
  }
  const int k = static_cast<int>(N.cols());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
  K.topLeftCorner(n, n) = p.H;
  K.topRightCorner(n, k) = N;
  K.bottomLeftCorner(k, n) = N.transpose();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(K).singularValues();
  return sv(0) / sv(sv.size() - 1);
}

double infNorm(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

std::string kktMessage(const KktResiduals& k) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "primal %.3g dual %.3g stationarity %.3g complementarity %.3g",
                k.primal, k.dual, k.stationarity, k.complementarity);
  return buf;
}

/// A small QP with random data and no constructed solution: random sides, widths and
/// equalities, so that a good share is infeasible, and in 30% of the cases a second row that is
/// -2 times the first (parallel normals, often both active or contradictory).
QpProblem makeRandomSmallQp(RandomStream& rng, int n, int m) {
  QpProblem p;
  p.log10_cond = rng.uniform(0.0, 6.0);
  p.H = testing::randomSpdMatrix(rng, n, p.log10_cond, 1.0);
  p.g.resize(n);
  for (int i = 0; i < n; ++i) p.g(i) = 3.0 * rng.normal();
  p.A.resize(m, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) p.A(i, j) = rng.normal();
  }
  if (m >= 2 && rng.uniform() < 0.3) p.A.row(1) = -2.0 * p.A.row(0);
  auto draw = [&](double* lo, double* hi) {
    const double centre = rng.normal();
    const double width = rng.uniform(0.0, 2.0);
    const double kind = rng.uniform();
    *lo = centre - 0.5 * width;
    *hi = centre + 0.5 * width;
    if (kind < 0.15) *lo = -kInf;
    if (kind > 0.85) *hi = kInf;
    if (kind > 0.45 && kind < 0.55) *hi = *lo;
  };
  p.lb.resize(n);
  p.ub.resize(n);
  p.lbA.resize(m);
  p.ubA.resize(m);
  for (int i = 0; i < n; ++i) draw(&p.lb(i), &p.ub(i));
  for (int i = 0; i < m; ++i) draw(&p.lbA(i), &p.ubA(i));
  return p;
}

// ---------------------------------------------------------------------------------------------
// Analytic cases.

TEST(DenseQpSolver, UnconstrainedProblemReturnsMinusHInverseG) {
  Eigen::Matrix2d H;
  H << 4.0, 1.0, 1.0, 3.0;
  const Eigen::Vector2d g(1.0, 2.0);
  DenseQpSolver solver(2, 0);
  ASSERT_EQ(solver.factorize(H), QpStatus::kOptimal);
  ASSERT_EQ(solver.solve(g, Eigen::Vector2d::Constant(-kInf), Eigen::Vector2d::Constant(kInf),
                         Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), Eigen::VectorXd(0)),
            QpStatus::kOptimal);
  const Eigen::Vector2d expected = -H.inverse() * g;
  EXPECT_LT((solver.x() - expected).cwiseAbs().maxCoeff(), kAnalyticTol);
  EXPECT_EQ(solver.stats().iterations, 0);
  EXPECT_EQ(solver.stats().active_constraints, 0);
}

TEST(DenseQpSolver, ActiveLowerBoundHasPositiveMultiplierAndUpperNegative) {
  // min 1/2 x^2 + x s.t. x >= -0.5: x = -0.5, y = x + 1 = 0.5 > 0.
  const Eigen::Matrix<double, 1, 1> H = Eigen::Matrix<double, 1, 1>::Identity();
  DenseQpSolver solver(1, 0);
  ASSERT_EQ(solver.factorize(H), QpStatus::kOptimal);
  const Eigen::MatrixXd A0(0, 1);
  const Eigen::VectorXd e0(0);
  ASSERT_EQ(solver.solve(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, -0.5),
                         Eigen::VectorXd::Constant(1, 2.0), A0, e0, e0),
            QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()(0), -0.5, kAnalyticTol);
  EXPECT_NEAR(solver.y_bounds()(0), 0.5, kAnalyticTol);
  // min 1/2 x^2 - x s.t. x <= 0.5: x = 0.5, y = x - 1 = -0.5 < 0.
  ASSERT_EQ(solver.solve(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, -2.0),
                         Eigen::VectorXd::Constant(1, 0.5), A0, e0, e0),
            QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()(0), 0.5, kAnalyticTol);
  EXPECT_NEAR(solver.y_bounds()(0), -0.5, kAnalyticTol);
}

TEST(DenseQpSolver, EqualityRowHoldsWithMultiplierOfEitherSign) {
  // min 1/2 |x|^2 s.t. x1 + x2 = c: x = (c/2, c/2), y = c/2, negative for c < 0.
  DenseQpSolver solver(2, 1);
  ASSERT_EQ(solver.factorize(Eigen::Matrix2d::Identity()), QpStatus::kOptimal);
  const Eigen::MatrixXd A = Eigen::RowVector2d(1.0, 1.0);
  for (const double c : {1.0, -1.0}) {
    const Eigen::VectorXd rhs = Eigen::VectorXd::Constant(1, c);
    ASSERT_EQ(solver.solve(Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(-kInf),
                           Eigen::Vector2d::Constant(kInf), A, rhs, rhs),
              QpStatus::kOptimal);
    EXPECT_NEAR(solver.x()(0), 0.5 * c, kAnalyticTol);
    EXPECT_NEAR(solver.x()(1), 0.5 * c, kAnalyticTol);
    EXPECT_NEAR(solver.y_general()(0), 0.5 * c, kAnalyticTol);
  }
}

TEST(DenseQpSolver, TwoSidedRowBecomesActiveAtTheSideThatIsViolated) {
  // min 1/2 |x - x0|^2 s.t. -1 <= x1 + x2 <= 1, x0 = (s, s): active at the upper side for s = 2
  // (x = (0.5, 0.5), y = -1.5), at the lower side for s = -2.
  DenseQpSolver solver(2, 1);
  ASSERT_EQ(solver.factorize(Eigen::Matrix2d::Identity()), QpStatus::kOptimal);
  const Eigen::MatrixXd A = Eigen::RowVector2d(1.0, 1.0);
  for (const double s : {2.0, -2.0}) {
    ASSERT_EQ(solver.solve(Eigen::Vector2d::Constant(-s), Eigen::Vector2d::Constant(-kInf),
                           Eigen::Vector2d::Constant(kInf), A, Eigen::VectorXd::Constant(1, -1.0),
                           Eigen::VectorXd::Constant(1, 1.0)),
              QpStatus::kOptimal);
    EXPECT_NEAR(solver.x()(0), 0.25 * s, kAnalyticTol);
    EXPECT_NEAR(solver.y_general()(0), -0.75 * s, kAnalyticTol);
  }
}

TEST(DenseQpSolver, DuplicatedEqualityAndDependentActiveRowsAreSolved) {
  // min 1/2 |x - (3, 3, 3)|^2 s.t. x1 + x2 = 1 twice (redundant), x1 + x2 <= 1 (dependent on
  // the equality, weakly active), x1 <= 0.75, x2 <= 0.5 (weakly active), x3 <= 1 (active).
  // Solution x = (0.5, 0.5, 1): the equality carries the gradient of the first two variables.
  DenseQpSolver solver(3, 3);
  ASSERT_EQ(solver.factorize(Eigen::Matrix3d::Identity()), QpStatus::kOptimal);
  Eigen::MatrixXd A(3, 3);
  A << 1, 1, 0, 1, 1, 0, 1, 1, 0;
  const Eigen::Vector3d lbA(1.0, 1.0, -kInf);
  const Eigen::Vector3d ubA(1.0, 1.0, 1.0);
  const Eigen::Vector3d lb = Eigen::Vector3d::Constant(-kInf);
  const Eigen::Vector3d ub(0.75, 0.5, 1.0);
  const Eigen::Vector3d g(-3.0, -3.0, -3.0);
  ASSERT_EQ(solver.solve(g, lb, ub, A, lbA, ubA), QpStatus::kOptimal);
  EXPECT_NEAR(solver.x()(0), 0.5, kAnalyticTol);
  EXPECT_NEAR(solver.x()(1), 0.5, kAnalyticTol);
  EXPECT_NEAR(solver.x()(2), 1.0, kAnalyticTol);
  EXPECT_NEAR(solver.y_bounds()(2), -2.0, kAnalyticTol);
  const KktResiduals k = kktResiduals(Eigen::Matrix3d::Identity(), g, lb, ub, A, lbA, ubA,
                                      solver.x(), solver.y_bounds(), solver.y_general());
  EXPECT_LT(k.max(), kKktTol) << kktMessage(k);
}

// ---------------------------------------------------------------------------------------------
// Random problems with a constructed KKT point.

class RandomKktProblems : public ::testing::TestWithParam<QpFamily> {
 protected:
  /// Problem i of this family: sizes n in 1..40, m in 0..40, log10(cond) in [0, 8].
  QpProblem problem(int i) const {
    RandomStream rng(
        kSeed, std::string("qp/") + testing::qpFamilyName(GetParam()) + "/" + std::to_string(i));
    const int n = 1 + static_cast<int>(rng.next() % kMaxN);
    const int m = static_cast<int>(rng.next() % (kMaxM + 1));
    const double log10_cond = rng.uniform(0.0, kMaxLog10Cond);
    return testing::makeKktProblem(rng, GetParam(), n, m, log10_cond);
  }
};

TEST_P(RandomKktProblems, SolutionsMeetScaledKktTolerances) {
  DenseQpSolver solver(kMaxN, kMaxM, randomSetOptions());
  KktResiduals worst;
  int max_iterations = 0;
  for (int i = 0; i < kProblemsPerFamily; ++i) {
    const QpProblem p = problem(i);
    ASSERT_EQ(solveProblem(solver, p), QpStatus::kOptimal)
        << "problem " << i << ": " << p.describe() << " status "
        << qpStatusName(solver.stats().status) << " after " << solver.stats().iterations;
    const KktResiduals k = residualsOf(solver, p);
    EXPECT_LT(k.primal, kKktTol) << "problem " << i << ": " << p.describe();
    EXPECT_LT(k.dual, kKktTol) << "problem " << i << ": " << p.describe();
    EXPECT_LT(k.stationarity, kKktTol) << "problem " << i << ": " << p.describe();
    EXPECT_LT(k.complementarity, kKktTol) << "problem " << i << ": " << p.describe();
    worst.primal = std::max(worst.primal, k.primal);
    worst.dual = std::max(worst.dual, k.dual);
    worst.stationarity = std::max(worst.stationarity, k.stationarity);
    worst.complementarity = std::max(worst.complementarity, k.complementarity);
    max_iterations = std::max(max_iterations, solver.stats().iterations);
  }
  std::printf("[ worst    ] %s: %s, most iterations %d\n", testing::qpFamilyName(GetParam()),
              kktMessage(worst).c_str(), max_iterations);
}

TEST_P(RandomKktProblems, DeferringTheInverseGivesTheSameSolutions) {
  // defer_inverse: where the solve adds a constraint it starts over from J0 and must give the
  // bits of the solver without the option; where none is added its unconstrained minimum by two
  // triangular solves must meet the same KKT tolerances.
  QpOptions deferred_options = randomSetOptions();
  deferred_options.defer_inverse = true;
  DenseQpSolver eager(kMaxN, kMaxM, randomSetOptions());
  int constrained = 0, unconstrained = 0;
  for (int i = 0; i < kProblemsPerFamily; ++i) {
    const QpProblem p = problem(i);
    DenseQpSolver deferred(kMaxN, kMaxM, deferred_options);  // no earlier solve to remember
    const QpStatus a = solveProblem(eager, p), b = solveProblem(deferred, p);
    ASSERT_EQ(a, b) << "problem " << i << ": " << p.describe();
    ASSERT_EQ(a, QpStatus::kOptimal) << "problem " << i << ": " << p.describe();
    // Where the unconstrained minimum lies on a constraint (weakly active), rounding decides
    // whether it counts as violated, so the two minima may be judged apart; the solver that adds
    // a constraint starts from J0's minimum, the other's solution must meet the tolerances.
    if (deferred.stats().iterations > 0) {
      ++constrained;
      ASSERT_EQ(deferred.stats().iterations, eager.stats().iterations) << "problem " << i;
      ASSERT_EQ(deferred.x(), eager.x()) << "problem " << i << ": " << p.describe();
      ASSERT_EQ(deferred.y_bounds(), eager.y_bounds()) << "problem " << i;
      ASSERT_EQ(deferred.y_general(), eager.y_general()) << "problem " << i;
      ASSERT_EQ(deferred.stats().active_constraints, eager.stats().active_constraints);
    } else {
      ++unconstrained;
      const KktResiduals k = residualsOf(deferred, p);
      EXPECT_LT(k.max(), kKktTol) << "problem " << i << ": " << p.describe() << kktMessage(k);
      EXPECT_LT(relativeObjectiveError(p, deferred.x(), eager.x()), kObjectiveTol)
          << "problem " << i << ": " << p.describe();
      EXPECT_EQ(deferred.stats().active_constraints, 0);
      if (eager.stats().iterations > 0) {
        EXPECT_TRUE(GetParam() == QpFamily::kWeaklyActive || GetParam() == QpFamily::kMixed)
            << "problem " << i << ": only a weakly active constraint may be judged apart";
      }
    }
  }
  std::printf("[ deferred ] %s: %d solves added constraints, %d did not\n",
              testing::qpFamilyName(GetParam()), constrained, unconstrained);
  if (GetParam() == QpFamily::kInactive) {
    EXPECT_EQ(constrained, 0);
  }
  if (GetParam() == QpFamily::kGeneric) {
    EXPECT_GT(constrained, kProblemsPerFamily / 2);
  }
}

TEST_P(RandomKktProblems, AWarmStartFromAWorkingSetReachesTheSolution) {
  // prepareWorkingSet with the cold solve's own working set, half of it, it and more, and a
  // random set: every solve reaches the solution to the KKT tolerances, and from the solution's
  // own working set without an iteration where no constraint is weakly active and none is an
  // equality.
  DenseQpSolver cold(kMaxN, kMaxM, randomSetOptions());
  DenseQpSolver warm(kMaxN, kMaxM, randomSetOptions());
  RandomStream pick(kSeed, std::string("qp/warm/") + testing::qpFamilyName(GetParam()));
  long cold_iterations = 0, warm_iterations = 0;
  for (int i = 0; i < kProblemsPerFamily; ++i) {
    const QpProblem p = problem(i);
    const QpStatus expected = solveProblem(cold, p);
    ASSERT_EQ(expected, QpStatus::kOptimal) << "problem " << i;
    const int n = p.n(), total = p.n() + p.m();
    std::vector<int> own;
    std::vector<std::int8_t> own_side;
    for (int c = 0; c < total; ++c) {
      if (cold.activeSide(c) == 0) continue;
      own.push_back(c);
      own_side.push_back(static_cast<std::int8_t>(cold.activeSide(c)));
    }
    bool equality = false;
    for (int c = 0; c < total; ++c) {
      const double lo = c < n ? p.lb(c) : p.lbA(c - n), hi = c < n ? p.ub(c) : p.ubA(c - n);
      equality = equality || lo == hi;
    }
    for (int variant = 0; variant < 4; ++variant) {
      std::vector<int> set;
      std::vector<std::int8_t> side;
      for (std::size_t k = 0; k < own.size(); ++k) {
        if (variant == 3 || (variant == 1 && pick.uniform(0, 1) < 0.5)) continue;
        set.push_back(own[k]);
        side.push_back(own_side[k]);
      }
      if (variant >= 2) {  // constraints that are not in the solution's working set
        for (int c = 0; c < total; ++c) {
          if (cold.activeSide(c) != 0 || pick.uniform(0, 1) > 0.2) continue;
          const double lo = c < n ? p.lb(c) : p.lbA(c - n), hi = c < n ? p.ub(c) : p.ubA(c - n);
          const bool lower = std::isfinite(lo) && (!std::isfinite(hi) || pick.uniform(0, 1) < 0.5);
          if (!lower && !std::isfinite(hi)) continue;
          set.push_back(c);
          side.push_back(lower ? 1 : -1);
        }
      }
      ASSERT_EQ(warm.factorize(p.H), QpStatus::kOptimal);
      warm.prepareWorkingSet(set.data(), side.data(), static_cast<int>(set.size()), p.A);
      ASSERT_EQ(warm.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA), QpStatus::kOptimal)
          << "problem " << i << ", variant " << variant << ": " << p.describe();
      const KktResiduals k = residualsOf(warm, p);
      EXPECT_LT(k.max(), kKktTol) << "problem " << i << ", variant " << variant << ": "
                                  << p.describe() << kktMessage(k);
      EXPECT_LT(relativeObjectiveError(p, warm.x(), cold.x()), kObjectiveTol)
          << "problem " << i << ", variant " << variant;
      const bool ties = GetParam() == QpFamily::kWeaklyActive || GetParam() == QpFamily::kMixed ||
                        GetParam() == QpFamily::kOverdetermined ||
                        GetParam() == QpFamily::kDependentRows ||
                        GetParam() == QpFamily::kDuplicatedRows;
      if (variant == 0) {
        cold_iterations += cold.stats().iterations;
        warm_iterations += warm.stats().iterations;
        if (!ties && !equality) {
          EXPECT_EQ(warm.stats().iterations, 0) << "problem " << i << ": " << p.describe();
        }
      }
    }
  }
  std::printf("[ warm     ] %s: %ld iterations from the solutions' own working sets, %ld cold\n",
              testing::qpFamilyName(GetParam()), warm_iterations, cold_iterations);
}

TEST_P(RandomKktProblems, SolutionsEqualTheConstructedKktPoint) {
  DenseQpSolver solver(kMaxN, kMaxM, randomSetOptions());
  double worst_x = 0.0;
  double worst_f = 0.0;
  double worst_y = 0.0;
  for (int i = 0; i < kProblemsPerFamily; ++i) {
    const QpProblem p = problem(i);
    ASSERT_EQ(solveProblem(solver, p), QpStatus::kOptimal) << "problem " << i;
    Eigen::VectorXd y(p.n() + p.m());
    Eigen::VectorXd y_star(p.n() + p.m());
    y << solver.y_bounds(), solver.y_general();
    y_star << p.y_bounds_star, p.y_general_star;
    const Eigen::VectorXd x = solver.x();
    // Errors relative to ||(x*, y*)||, per unit of the working set's KKT condition number.
    const double xy_norm = std::max(infNorm(p.x_star), infNorm(y_star));
    const double kappa = activeKktConditionNumber(p, solver);
    const double ex = infNorm(x - p.x_star) / xy_norm / kappa;
    EXPECT_LT(ex, kSolutionTolPerCond) << "problem " << i << ": " << p.describe();
    const double ef = relativeObjectiveError(p, x, p.x_star);
    EXPECT_LT(ef, kObjectiveTol) << "problem " << i << ": " << p.describe();
    worst_x = std::max(worst_x, ex);
    worst_f = std::max(worst_f, ef);
    if (p.unique_multipliers) {
      const double ey = infNorm(y - y_star) / xy_norm / kappa;
      EXPECT_LT(ey, kSolutionTolPerCond) << "problem " << i << ": " << p.describe();
      worst_y = std::max(worst_y, ey);
    }
  }
  std::printf(
      "[ worst    ] %s: |x - x*| %.3g, |y - y*| %.3g (relative, per unit of cond(K)), "
      "objective %.3g\n",
      testing::qpFamilyName(GetParam()), worst_x, worst_y, worst_f);
}

INSTANTIATE_TEST_SUITE_P(Families, RandomKktProblems,
                         ::testing::Values(QpFamily::kInactive, QpFamily::kGeneric,
                                           QpFamily::kEquality, QpFamily::kOverdetermined,
                                           QpFamily::kDependentRows, QpFamily::kDuplicatedRows,
                                           QpFamily::kWeaklyActive, QpFamily::kMixed),
                         [](const ::testing::TestParamInfo<QpFamily>& info) {
                           return std::string(testing::qpFamilyName(info.param));
                         });

// ---------------------------------------------------------------------------------------------
// Brute force on small random problems (feasible and infeasible).

TEST(DenseQpSolver, SmallProblemsMatchBruteForceEnumeration) {
  constexpr int kProblems = 1000;
  DenseQpSolver solver(4, 4);
  int infeasible = 0;
  int with_active = 0;
  for (int i = 0; i < kProblems; ++i) {
    RandomStream rng(kSeed, "qp/brute/" + std::to_string(i));
    const int n = 1 + static_cast<int>(rng.next() % 4);
    const int m = static_cast<int>(rng.next() % 5);
    const QpProblem p = makeRandomSmallQp(rng, n, m);
    const BruteForceSolution ref = testing::bruteForceQp(p);
    const QpStatus status = solveProblem(solver, p);
    if (!ref.feasible) {
      EXPECT_EQ(status, QpStatus::kInfeasible) << "problem " << i << ": " << p.describe();
      ++infeasible;
      continue;
    }
    ASSERT_EQ(status, QpStatus::kOptimal) << "problem " << i << ": " << p.describe();
    const Eigen::VectorXd x = solver.x();
    EXPECT_LT(relativeObjectiveError(p, x, ref.x), kObjectiveTol) << "problem " << i;
    EXPECT_LT(infNorm(x - ref.x) / std::max(1.0, infNorm(ref.x)),
              kSolutionTolPerCond * std::pow(10.0, p.log10_cond))
        << "problem " << i << ": " << p.describe();
    const KktResiduals k = residualsOf(solver, p);
    EXPECT_LT(k.max(), kKktTol) << "problem " << i << ": " << kktMessage(k);
    if (solver.stats().active_constraints > 0) ++with_active;
  }
  // The set exercises both outcomes and active sets.
  EXPECT_GT(infeasible, kProblems / 10);
  EXPECT_GT(with_active, kProblems / 4);
  std::printf("[ coverage ] %d infeasible, %d with active constraints of %d\n", infeasible,
              with_active, kProblems);
}

TEST(DenseQpSolver, TheAvx2KernelsGiveTheBaselineKernelsBits) {
  // The factorization runs on kernels four lanes wide where the CPU has AVX2; every entry is
  // the baseline kernels' expression, so the solutions must agree to the last bit, for every
  // size (the remainders of four and of two lanes) and conditioning.
  if (!ocp::kernels::avx2Available()) GTEST_SKIP() << "no AVX2 kernels on this CPU or build";
  QpOptions baseline_options;
  baseline_options.avx2_kernels = false;
  DenseQpSolver wide(48, 8), baseline(48, 8, baseline_options);
  int compared = 0;
  for (int i = 0; i < 300; ++i) {
    RandomStream rng(kSeed, "qp/avx2/" + std::to_string(i));
    const int n = 1 + i % 48;
    const QpProblem p = makeRandomSmallQp(rng, n, static_cast<int>(rng.next() % 9));
    const QpStatus a = solveProblem(wide, p), b = solveProblem(baseline, p);
    ASSERT_EQ(a, b) << "problem " << i << ": " << p.describe();
    if (a != QpStatus::kOptimal) continue;
    ++compared;
    for (int j = 0; j < n; ++j) {
      ASSERT_EQ(wide.x()(j), baseline.x()(j)) << "problem " << i << ", x(" << j << ")";
      ASSERT_EQ(wide.y_bounds()(j), baseline.y_bounds()(j)) << "problem " << i;
    }
  }
  EXPECT_GT(compared, 50);
}

/// A random symmetric positive definite n x n matrix, eigenvalues from 1 to 1e4.
Eigen::MatrixXd randomSpd(RandomStream& rng, int n) {
  Eigen::MatrixXd M(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) M(i, j) = rng.uniform(-1.0, 1.0);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = std::pow(10.0, 4.0 * rng.uniform(0.0, 1.0));
  return Q * d.asDiagonal() * Q.transpose();
}

TEST(DenseQpKernels, TheFactorizationGivesJ0AndItsSquaredNormAlikeOnBothPaths) {
  // choleskyAndInverse: H = L L', J0 = L^{-T}, J0t = J0' and ||J0||_F^2, every size (the
  // remainders of four lanes and of the squares' four partial sums), the two paths bit for bit.
  for (int n = 1; n <= 40; ++n) {
    RandomStream rng(kSeed, "qp/kernels/" + std::to_string(n));
    const Eigen::MatrixXd H = randomSpd(rng, n);
    Eigen::MatrixXd L[2], J0[2], J0t[2];
    double sq[2] = {-1.0, -1.0};
    for (int path = 0; path < 2; ++path) {
      L[path] = Eigen::MatrixXd::Zero(n, n);
      J0[path] = Eigen::MatrixXd::Zero(n, n);
      J0t[path] = Eigen::MatrixXd::Zero(n, n);
      ASSERT_TRUE(kernels::choleskyAndInverse(H.data(), n, n, 1e-14, L[path].data(), n,
                                              J0[path].data(), n, J0t[path].data(), n, &sq[path],
                                              path == 1))
          << "n = " << n;
    }
    const Eigen::MatrixXd Ll = L[0].triangularView<Eigen::Lower>();
    EXPECT_LT((Ll * Ll.transpose() - H).norm(), 1e-12 * H.norm()) << "n = " << n;
    EXPECT_LT((J0[0].transpose() * Ll - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-10)
        << "n = " << n;
    EXPECT_EQ(J0t[0], J0[0].transpose()) << "n = " << n;
    const double expected = J0[0].squaredNorm();
    EXPECT_NEAR(sq[0], expected, 1e-14 * n * expected) << "n = " << n;
    if (!kernels::avx2Available()) continue;
    EXPECT_EQ(L[1], L[0]) << "n = " << n;
    EXPECT_EQ(J0[1], J0[0]) << "n = " << n;
    EXPECT_EQ(J0t[1], J0t[0]) << "n = " << n;
    EXPECT_EQ(sq[1], sq[0]) << "n = " << n;
  }
}

TEST(DenseQpKernels, TheFactorizationInTwoHalvesGivesTheCombinedOnesBits) {
  // cholesky() then inverseOfCholesky(): the L, J0, J0t and squared norm of choleskyAndInverse
  // bit for bit, with 1 / L(k, k) alongside, on both paths; a matrix that is not positive
  // definite is refused by both.
  for (int n = 1; n <= 40; ++n) {
    RandomStream rng(kSeed, "qp/halves/" + std::to_string(n));
    const Eigen::MatrixXd H = randomSpd(rng, n);
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n), J0 = L, J0t = L;
    double sq = -1.0;
    ASSERT_TRUE(kernels::choleskyAndInverse(H.data(), n, n, 1e-14, L.data(), n, J0.data(), n,
                                            J0t.data(), n, &sq, false));
    for (const bool avx2 : {false, true}) {
      if (avx2 && !kernels::avx2Available()) continue;
      Eigen::MatrixXd L2 = Eigen::MatrixXd::Zero(n, n), J02 = L2, J0t2 = L2;
      Eigen::VectorXd inv(n);
      double sq2 = -1.0;
      ASSERT_TRUE(kernels::cholesky(H.data(), n, n, 1e-14, L2.data(), n, inv.data(), avx2));
      EXPECT_EQ(L2, L) << "n = " << n << (avx2 ? ", AVX2" : "");
      for (int k = 0; k < n; ++k) EXPECT_EQ(inv(k), 1.0 / L(k, k)) << "n = " << n;
      kernels::inverseOfCholesky(L2.data(), n, n, inv.data(), J02.data(), n, J0t2.data(), n, &sq2,
                                 avx2);
      EXPECT_EQ(J02, J0) << "n = " << n << (avx2 ? ", AVX2" : "");
      EXPECT_EQ(J0t2, J0t) << "n = " << n << (avx2 ? ", AVX2" : "");
      EXPECT_EQ(sq2, sq) << "n = " << n << (avx2 ? ", AVX2" : "");
    }
    if (n < 2) continue;
    Eigen::MatrixXd indefinite = H;
    indefinite(n - 1, n - 1) = -1.0;
    Eigen::VectorXd inv(n);
    EXPECT_FALSE(kernels::cholesky(indefinite.data(), n, n, 1e-14, L.data(), n, inv.data()));
  }
}

TEST(DenseQpKernels, TheCholeskySolveSolvesAndIsAlikeOnBothPaths) {
  // x = H^{-1} g from cholesky()'s L: the residual H x - g at rounding level relative to
  // cond(H) <= 1e4, every size, the two paths bit for bit.
  for (int n = 1; n <= 40; ++n) {
    RandomStream rng(kSeed, "qp/cholesky_solve/" + std::to_string(n));
    const Eigen::MatrixXd H = randomSpd(rng, n);
    Eigen::VectorXd g(n);
    for (int i = 0; i < n; ++i) g(i) = rng.uniform(-1.0, 1.0);
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd inv(n), y(n), x[2] = {Eigen::VectorXd::Constant(n, kNaN),
                                          Eigen::VectorXd::Constant(n, kNaN)};
    ASSERT_TRUE(kernels::cholesky(H.data(), n, n, 1e-14, L.data(), n, inv.data()));
    for (int path = 0; path < 2; ++path) {
      kernels::choleskySolve(L.data(), n, n, inv.data(), g.data(), y.data(), x[path].data(),
                             path == 1);
    }
    const Eigen::VectorXd expected = H.llt().solve(g);
    EXPECT_LT((H * x[0] - g).norm(), 1e-12 * H.norm() * x[0].norm()) << "n = " << n;
    EXPECT_LT((x[0] - expected).norm(), 1e-10 * expected.norm()) << "n = " << n;
    if (kernels::avx2Available()) {
      EXPECT_EQ(x[1], x[0]) << "n = " << n;
    }
  }
}

TEST(DenseQpSolver, ADeferredInverseIsFormedWhereTheSolvesNeedIt) {
  // After a solve that added constraints the next factorization forms J0 as the solver without
  // the option does, so an unconstrained solve then has that solver's bits; so it has after
  // formInverse(); the inverse is deferred again after a solve that added none.
  RandomStream rng(kSeed, "qp/deferred/sequence");
  const QpProblem constrained = testing::makeMheLikeProblem(rng, 4);
  const QpProblem free = testing::makeMheLikeProblem(rng, 0);
  QpOptions o;
  o.defer_inverse = true;
  DenseQpSolver eager(36, 0), deferred(36, 0, o);
  ASSERT_EQ(solveProblem(eager, free), QpStatus::kOptimal);
  const Eigen::VectorXd x_eager = eager.x();
  ASSERT_EQ(eager.stats().iterations, 0);

  ASSERT_EQ(solveProblem(deferred, constrained), QpStatus::kOptimal);
  ASSERT_GT(deferred.stats().iterations, 0);
  ASSERT_EQ(solveProblem(deferred, free), QpStatus::kOptimal);  // J0 formed in factorize()
  EXPECT_EQ(deferred.x(), x_eager);

  ASSERT_EQ(solveProblem(deferred, free), QpStatus::kOptimal);  // deferred: triangular solves
  const Eigen::VectorXd x_solves = deferred.x();
  EXPECT_LT((x_solves - x_eager).norm(), 1e-12 * x_eager.norm());
  ASSERT_EQ(deferred.factorize(free.H), QpStatus::kOptimal);
  ASSERT_EQ(deferred.solve(free.g, free.lb, free.ub, free.A, free.lbA, free.ubA),
            QpStatus::kOptimal);
  EXPECT_EQ(deferred.x(), x_solves);  // the same route again: the same bits

  ASSERT_EQ(deferred.factorize(free.H), QpStatus::kOptimal);
  deferred.formInverse();
  ASSERT_EQ(deferred.solve(free.g, free.lb, free.ub, free.A, free.lbA, free.ubA),
            QpStatus::kOptimal);
  EXPECT_EQ(deferred.x(), x_eager);
}

TEST(DenseQpKernels, TheTriangularProductsAreTheProductsAndAlikeOnBothPaths) {
  // out = M v over M's lower or upper triangle (the other one holds zeros, as J0 and J0' do),
  // v zero before `first` where told: every size and start, against Eigen's product, and the two
  // paths bit for bit.
  for (int n = 1; n <= 40; ++n) {
    RandomStream rng(kSeed, "qp/triangular/" + std::to_string(n));
    Eigen::MatrixXd M(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) M(i, j) = rng.uniform(-1.0, 1.0);
    for (const bool lower : {true, false}) {
      const Eigen::MatrixXd T = lower ? Eigen::MatrixXd(M.triangularView<Eigen::Lower>())
                                      : Eigen::MatrixXd(M.triangularView<Eigen::Upper>());
      for (int first = 0; first < n; first += lower ? n : 1) {
        Eigen::VectorXd v(n);
        for (int i = 0; i < n; ++i) v(i) = i < first ? 0.0 : rng.uniform(-1.0, 1.0);
        Eigen::VectorXd out[2] = {Eigen::VectorXd::Constant(n, kNaN),
                                  Eigen::VectorXd::Constant(n, kNaN)};
        for (int path = 0; path < 2; ++path) {
          kernels::triangularTimes(T.data(), n, n, v.data(), out[path].data(), lower, first,
                                   path == 1);
        }
        const Eigen::VectorXd expected = T * v;
        EXPECT_LT((out[0] - expected).lpNorm<Eigen::Infinity>(), 1e-14 * n)
            << "n = " << n << (lower ? ", lower" : ", upper") << ", first = " << first;
        if (kernels::avx2Available()) {
          EXPECT_EQ(out[1], out[0])
              << "n = " << n << (lower ? ", lower" : ", upper") << ", first = " << first;
        }
      }
    }
  }
}

TEST(DenseQpSolver, ANonFiniteEntryAnywhereInTheHessianIsReported) {
  // The finiteness check runs over H's columns in blocks of eight, then of two, then one entry:
  // sizes with each remainder, and a NaN or an infinity at every position.
  for (const int n : {1, 3, 8, 11, 17}) {
    DenseQpSolver solver(n, 0);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        for (const double bad : {kNaN, kInf, -kInf}) {
          Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n, n);
          H(i, j) = bad;
          EXPECT_EQ(solver.factorize(H), QpStatus::kNonFinite)
              << "n = " << n << ", H(" << i << ", " << j << ") = " << bad;
        }
      }
    }
    EXPECT_EQ(solver.factorize(Eigen::MatrixXd::Identity(n, n)), QpStatus::kOptimal);
  }
}

/// One row over two variables in a box, for the row data's shape check.
struct BoxProblemForRows {
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g = Eigen::Vector2d(-3.0, 1.0);
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(2, -1.0);
  Eigen::VectorXd ub = Eigen::VectorXd::Constant(2, 1.0);
  Eigen::MatrixXd A = Eigen::RowVector2d(1.0, 1.0);
  Eigen::VectorXd lbA = Eigen::VectorXd::Constant(1, -0.5);
  Eigen::VectorXd ubA = Eigen::VectorXd::Constant(1, 0.5);
};

TEST(DenseQpSolver, AnalyzeRowsFindsEachColumnsNonzeroRowsAndTheRowNorms) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 3);
  A(1, 0) = 3.0;
  A(3, 0) = -4.0;  // rows 1..3, a zero between
  A(0, 2) = 2.0;   // column 1 is zero
  const QpRowData d = DenseQpSolver::analyzeRows(A);
  ASSERT_EQ(d.row_begin.size(), 3u);
  ASSERT_EQ(d.row_end.size(), 3u);
  EXPECT_EQ(d.row_begin[0], 1);
  EXPECT_EQ(d.row_end[0], 4);
  EXPECT_EQ(d.row_begin[1], d.row_end[1]);
  EXPECT_EQ(d.row_begin[2], 0);
  EXPECT_EQ(d.row_end[2], 1);
  ASSERT_EQ(d.norms.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(d.norms(i), A.row(i).norm()) << "row " << i;
  // Dense rows of every length the NMPC and the MHE have: the same sum as the row's own norm.
  for (int cols = 1; cols <= 40; ++cols) {
    RandomStream rng(kSeed, "qp/rownorms/" + std::to_string(cols));
    Eigen::MatrixXd D(7, cols);
    for (int i = 0; i < D.rows(); ++i) {
      for (int j = 0; j < cols; ++j) D(i, j) = rng.normal() * std::pow(10.0, rng.uniform(-3, 3));
    }
    const QpRowData dd = DenseQpSolver::analyzeRows(D);
    for (int i = 0; i < D.rows(); ++i) ASSERT_EQ(dd.norms(i), D.row(i).norm()) << cols << ", " << i;
  }
}

TEST(DenseQpSolver, TheRowDataOfAConstantMatrixGivesTheBitsOfTheSolveWithoutIt) {
  // Random problems whose rows have zeros the products may skip: zero columns, leading and
  // trailing zeros in a column, zeros inside a column's range, and rows of the NMPC's shape.
  // With the row data the solver must take the same steps to the same bits.
  DenseQpSolver with(kMaxN, kMaxM, randomSetOptions()), without(kMaxN, kMaxM, randomSetOptions());
  int compared = 0, with_rows_active = 0;
  for (int i = 0; i < 400; ++i) {
    RandomStream rng(kSeed, "qp/rowdata/" + std::to_string(i));
    const int n = 1 + i % 32;
    QpProblem p = makeRandomSmallQp(rng, n, 1 + static_cast<int>(rng.next() % 12));
    for (int j = 0; j < n; ++j) {
      const double kind = rng.uniform();
      const int m = p.m();
      const int begin = static_cast<int>(rng.next() % (m + 1));
      const int end = begin + static_cast<int>(rng.next() % (m - begin + 1));
      for (int r = 0; r < m; ++r) {
        if (kind < 0.2 || (kind < 0.7 && (r < begin || r >= end)) || rng.uniform() < 0.1) {
          p.A(r, j) = rng.uniform() < 0.5 ? 0.0 : -0.0;
        }
      }
    }
    const QpRowData rows = DenseQpSolver::analyzeRows(p.A);
    const QpStatus a = with.factorize(p.H), b = without.factorize(p.H);
    ASSERT_EQ(a, b);
    if (a != QpStatus::kOptimal) continue;
    const QpStatus sa = with.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA, &rows);
    const QpStatus sb = without.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA);
    ASSERT_EQ(sa, sb) << "problem " << i << ": " << p.describe();
    ASSERT_EQ(with.stats().iterations, without.stats().iterations) << "problem " << i;
    ++compared;
    for (int j = 0; j < n; ++j) {
      ASSERT_EQ(with.x()(j), without.x()(j)) << "problem " << i << ", x(" << j << ")";
      ASSERT_EQ(with.y_bounds()(j), without.y_bounds()(j)) << "problem " << i;
    }
    for (int r = 0; r < p.m(); ++r) {
      ASSERT_EQ(with.y_general()(r), without.y_general()(r)) << "problem " << i << ", row " << r;
      with_rows_active += with.activeSide(n + r) != 0;
    }
  }
  for (int active = 0; active <= 6; ++active) {
    RandomStream rng(kSeed, "qp/rowdata/nmpc/" + std::to_string(active));
    const QpProblem p = testing::makeNmpcLikeProblem(rng, active / 2, active - active / 2);
    const QpRowData rows = DenseQpSolver::analyzeRows(p.A);
    ASSERT_EQ(with.factorize(p.H), QpStatus::kOptimal);
    ASSERT_EQ(without.factorize(p.H), QpStatus::kOptimal);
    ASSERT_EQ(with.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA, &rows), QpStatus::kOptimal);
    ASSERT_EQ(without.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA), QpStatus::kOptimal);
    for (int j = 0; j < p.n(); ++j) ASSERT_EQ(with.x()(j), without.x()(j)) << active << ", " << j;
    ++compared;
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(with_rows_active, 50);  // the rows did take part
}

TEST(DenseQpSolver, RowDataOfAnotherShapeIsRefused) {
  BoxProblemForRows p;
  DenseQpSolver solver(4, 4);
  ASSERT_EQ(solver.factorize(p.H), QpStatus::kOptimal);
  const QpRowData wrong = DenseQpSolver::analyzeRows(Eigen::MatrixXd::Ones(2, 2));
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA, &wrong), QpStatus::kInvalidDimensions);
  // The right rows, the wrong number of columns.
  const QpRowData wrong_columns = DenseQpSolver::analyzeRows(Eigen::MatrixXd::Ones(1, 3));
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA, &wrong_columns),
            QpStatus::kInvalidDimensions);
  const QpRowData right = DenseQpSolver::analyzeRows(p.A);
  EXPECT_EQ(solver.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA, &right), QpStatus::kOptimal);
}

// ---------------------------------------------------------------------------------------------
// Infeasibility, non-convexity, non-finite input, the iteration cap, dimensions.

struct BoxProblem {
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(2, -1.0);
  Eigen::VectorXd ub = Eigen::VectorXd::Constant(2, 1.0);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(0, 2);
  Eigen::VectorXd lbA = Eigen::VectorXd::Zero(0);
  Eigen::VectorXd ubA = Eigen::VectorXd::Zero(0);

  QpStatus solve(DenseQpSolver& solver) const {
    const QpStatus f = solver.factorize(H);
    if (f != QpStatus::kOptimal) return f;
    return solver.solve(g, lb, ub, A, lbA, ubA);
  }
};

TEST(DenseQpSolver, LowerBoundAboveUpperBoundIsInfeasible) {
  BoxProblem p;
  p.lb(1) = 2.0;
  DenseQpSolver solver(2, 2);
  EXPECT_EQ(p.solve(solver), QpStatus::kInfeasible);
}

TEST(DenseQpSolver, RowWithLowerAboveUpperIsInfeasible) {
  BoxProblem p;
  p.A = Eigen::RowVector2d(1.0, -1.0);
  p.lbA = Eigen::VectorXd::Constant(1, 0.5);
  p.ubA = Eigen::VectorXd::Constant(1, 0.25);
  DenseQpSolver solver(2, 2);
  EXPECT_EQ(p.solve(solver), QpStatus::kInfeasible);
}

TEST(DenseQpSolver, ContradictoryRowsAreInfeasible) {
  // x1 + x2 >= 1 and x1 + x2 <= 0 as two rows.
  BoxProblem p;
  p.A.resize(2, 2);
  p.A << 1, 1, 1, 1;
  p.lbA = Eigen::Vector2d(1.0, -kInf);
  p.ubA = Eigen::Vector2d(kInf, 0.0);
  DenseQpSolver solver(2, 2);
  EXPECT_EQ(p.solve(solver), QpStatus::kInfeasible);
}

TEST(DenseQpSolver, RowOutsideTheBoxIsInfeasible) {
  // x in [-1, 1]^2 and x1 + x2 >= 2.5.
  BoxProblem p;
  p.A = Eigen::RowVector2d(1.0, 1.0);
  p.lbA = Eigen::VectorXd::Constant(1, 2.5);
  p.ubA = Eigen::VectorXd::Constant(1, kInf);
  DenseQpSolver solver(2, 2);
  EXPECT_EQ(p.solve(solver), QpStatus::kInfeasible);
}

TEST(DenseQpSolver, InconsistentEqualitiesAreInfeasible) {
  // x1 + x2 = 1 and 2 x1 + 2 x2 = 3.
  BoxProblem p;
  p.lb.setConstant(-kInf);
  p.ub.setConstant(kInf);
  p.A.resize(2, 2);
  p.A << 1, 1, 2, 2;
  p.lbA = Eigen::Vector2d(1.0, 3.0);
  p.ubA = p.lbA;
  DenseQpSolver solver(2, 2);
  EXPECT_EQ(p.solve(solver), QpStatus::kInfeasible);
}

TEST(DenseQpSolver, RandomFarkasCertifiedProblemsAreInfeasible) {
  // Rows a_1..a_k, a_{k+1} = -sum w_i a_i (w > 0) and a_i x >= b_i with sum w_i b_i + b_{k+1} > 0
  // have no solution; half of the rows are posed as upper bounds of -a_i. Other rows are random
  // and loose.
  constexpr int kProblems = 200;
  DenseQpSolver solver(kMaxN, kMaxM);
  for (int i = 0; i < kProblems; ++i) {
    RandomStream rng(kSeed, "qp/farkas/" + std::to_string(i));
    const int n = 1 + static_cast<int>(rng.next() % 20);
    const int k = 1 + static_cast<int>(rng.next() % n);
    const int extra = static_cast<int>(rng.next() % 10);
    const int m = k + 1 + extra;
    QpProblem p;
    p.H = testing::randomSpdMatrix(rng, n, rng.uniform(0.0, 6.0), 1.0);
    p.g.resize(n);
    for (int j = 0; j < n; ++j) p.g(j) = rng.normal();
    p.lb = Eigen::VectorXd::Constant(n, -kInf);
    p.ub = Eigen::VectorXd::Constant(n, kInf);
    p.A.resize(m, n);
    p.lbA.resize(m);
    p.ubA.resize(m);
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(n);
    double b_sum = 0.0;
    for (int r = 0; r < k; ++r) {
      for (int j = 0; j < n; ++j) p.A(r, j) = rng.normal();
      const double w = rng.uniform(0.1, 2.0);
      const double b = rng.normal();
      sum += w * p.A.row(r);
      b_sum += w * b;
      p.lbA(r) = b;
      p.ubA(r) = kInf;
    }
    p.A.row(k) = -sum;
    p.lbA(k) = -b_sum + rng.uniform(0.1, 1.0);
    p.ubA(k) = kInf;
    for (int r = k + 1; r < m; ++r) {
      for (int j = 0; j < n; ++j) p.A(r, j) = rng.normal();
      p.lbA(r) = -100.0;
      p.ubA(r) = 100.0;
    }
    for (int r = 0; r <= k; ++r) {
      if (rng.uniform() < 0.5) {
        p.A.row(r) = -p.A.row(r);
        p.ubA(r) = -p.lbA(r);
        p.lbA(r) = -kInf;
      }
    }
    EXPECT_EQ(solveProblem(solver, p), QpStatus::kInfeasible) << "problem " << i;
  }
}

TEST(DenseQpSolver, IndefiniteOrSingularHessianIsNotConvex) {
  DenseQpSolver solver(3, 0);
  Eigen::Matrix3d indefinite;
  indefinite << 2, 0, 0, 0, -1, 0, 0, 0, 1;
  EXPECT_EQ(solver.factorize(indefinite), QpStatus::kNotConvex);
  Eigen::Matrix3d singular;
  singular << 1, 1, 0, 1, 1, 0, 0, 0, 1;
  EXPECT_EQ(solver.factorize(singular), QpStatus::kNotConvex);
  EXPECT_EQ(solver.factorize(Eigen::Matrix3d::Zero()), QpStatus::kNotConvex);
  // A random PSD matrix of rank n - 1 (floating-point, so the last pivot is rounding noise).
  RandomStream rng(kSeed, "qp/singular");
  Eigen::MatrixXd B(30, 29);
  for (int j = 0; j < 29; ++j) {
    for (int i = 0; i < 30; ++i) B(i, j) = rng.normal();
  }
  DenseQpSolver big(30, 0);
  EXPECT_EQ(big.factorize(B * B.transpose()), QpStatus::kNotConvex);
  // And the solver refuses to solve after a failed factorization.
  EXPECT_EQ(big.solve(Eigen::VectorXd::Zero(30), Eigen::VectorXd::Constant(30, -1.0),
                      Eigen::VectorXd::Constant(30, 1.0), Eigen::MatrixXd(0, 30),
                      Eigen::VectorXd(0), Eigen::VectorXd(0)),
            QpStatus::kNotFactorized);
}

TEST(DenseQpSolver, NonFiniteInputIsReportedNeverOptimal) {
  DenseQpSolver solver(2, 1);
  {
    BoxProblem p;
    p.H(1, 0) = kNaN;
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
  }
  {
    BoxProblem p;
    p.H(0, 1) = kInf;
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
  }
  {
    BoxProblem p;
    p.g(0) = kNaN;
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
  }
  {
    BoxProblem p;
    p.g(1) = -kInf;
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
  }
  {
    BoxProblem p;
    p.ub(0) = kNaN;
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
  }
  {
    BoxProblem p;
    p.A = Eigen::RowVector2d(kInf, 1.0);
    p.lbA = Eigen::VectorXd::Constant(1, 0.0);
    p.ubA = Eigen::VectorXd::Constant(1, 1.0);
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
  }
  {
    BoxProblem p;
    p.A = Eigen::RowVector2d(1.0, 1.0);
    p.lbA = Eigen::VectorXd::Constant(1, kNaN);
    p.ubA = Eigen::VectorXd::Constant(1, 1.0);
    EXPECT_EQ(p.solve(solver), QpStatus::kNonFinite);
    EXPECT_TRUE(solver.x().allFinite());
  }
}

TEST(DenseQpSolver, IterationCapIsRespected) {
  // min 1/2 |x - 2|^2 over the unit box needs three adds.
  const Eigen::VectorXd g = Eigen::VectorXd::Constant(3, -2.0);
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(3, -1.0);
  const Eigen::VectorXd ub = Eigen::VectorXd::Constant(3, 1.0);
  const Eigen::MatrixXd A(0, 3);
  const Eigen::VectorXd e0(0);
  QpOptions capped;
  capped.max_iterations = 1;
  DenseQpSolver solver(3, 0, capped);
  ASSERT_EQ(solver.factorize(Eigen::Matrix3d::Identity()), QpStatus::kOptimal);
  EXPECT_EQ(solver.solve(g, lb, ub, A, e0, e0), QpStatus::kIterationLimit);
  EXPECT_EQ(solver.stats().status, QpStatus::kIterationLimit);
  EXPECT_EQ(solver.stats().iterations, 1);
  EXPECT_EQ(solver.stats().active_constraints, 1);

  DenseQpSolver uncapped(3, 0);
  ASSERT_EQ(uncapped.factorize(Eigen::Matrix3d::Identity()), QpStatus::kOptimal);
  EXPECT_EQ(uncapped.solve(g, lb, ub, A, e0, e0), QpStatus::kOptimal);
  EXPECT_EQ(uncapped.stats().iterations, 3);

  // The cap also binds on random problems that need many iterations.
  QpOptions five;
  five.max_iterations = 5;
  DenseQpSolver capped_random(kMaxN, kMaxM, five);
  DenseQpSolver reference(kMaxN, kMaxM, randomSetOptions());
  int capped_count = 0;
  for (int i = 0; i < 50; ++i) {
    RandomStream rng(kSeed, "qp/cap/" + std::to_string(i));
    const QpProblem p = testing::makeKktProblem(rng, QpFamily::kMixed, 30, 30, 3.0);
    ASSERT_EQ(solveProblem(reference, p), QpStatus::kOptimal);
    const QpStatus status = solveProblem(capped_random, p);
    EXPECT_LE(capped_random.stats().iterations, five.max_iterations);
    if (reference.stats().iterations > five.max_iterations) {
      EXPECT_EQ(status, QpStatus::kIterationLimit) << "problem " << i;
      ++capped_count;
    } else {
      EXPECT_EQ(status, QpStatus::kOptimal) << "problem " << i;
    }
  }
  EXPECT_GT(capped_count, 0);
}

TEST(DenseQpSolver, InvalidDimensionsAreReported) {
  DenseQpSolver solver(2, 1);
  EXPECT_EQ(solver.factorize(Eigen::MatrixXd::Identity(3, 3)), QpStatus::kInvalidDimensions);
  EXPECT_EQ(solver.factorize(Eigen::MatrixXd::Identity(2, 1)), QpStatus::kInvalidDimensions);
  ASSERT_EQ(solver.factorize(Eigen::Matrix2d::Identity()), QpStatus::kOptimal);
  const Eigen::Vector2d v = Eigen::Vector2d::Zero();
  const Eigen::VectorXd one = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(solver.solve(Eigen::Vector3d::Zero(), v, v, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0),
                         Eigen::VectorXd(0)),
            QpStatus::kInvalidDimensions);
  EXPECT_EQ(solver.solve(v, v, v, Eigen::MatrixXd::Zero(1, 3), one, one),
            QpStatus::kInvalidDimensions);
  EXPECT_EQ(solver.solve(v, v, v, Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d::Zero(),
                         Eigen::Vector2d::Zero()),
            QpStatus::kInvalidDimensions);
  EXPECT_EQ(solver.solve(v, v, v, Eigen::MatrixXd::Zero(1, 2), Eigen::Vector2d::Zero(), one),
            QpStatus::kInvalidDimensions);
}

TEST(DenseQpSolver, StatusNamesAreDistinct) {
  const QpStatus all[] = {QpStatus::kOptimal,        QpStatus::kInfeasible,
                          QpStatus::kIterationLimit, QpStatus::kNotConvex,
                          QpStatus::kNonFinite,      QpStatus::kInvalidDimensions,
                          QpStatus::kNotFactorized};
  for (const QpStatus a : all) {
    for (const QpStatus b : all) {
      if (a != b) {
        EXPECT_STRNE(qpStatusName(a), qpStatusName(b));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Real-time use: one factorization, many feedback solves, no allocation.

TEST(DenseQpSolver, FactorizeOnceSolveManyEqualsFactorizeEachTime) {
  constexpr int kSolves = 60;
  RandomStream rng(kSeed, "qp/realtime");
  const QpProblem base = testing::makeNmpcLikeProblem(rng, 2, 2);
  DenseQpSolver once(base.n(), base.m());
  ASSERT_EQ(once.factorize(base.H), QpStatus::kOptimal);
  int with_active = 0;
  for (int s = 0; s < kSolves; ++s) {
    // New gradient and right-hand sides, the way a new measurement changes them.
    QpProblem p = base;
    for (int i = 0; i < p.n(); ++i) p.g(i) += 3.0 * rng.normal();
    const double shift = rng.uniform(-0.02, 0.02);
    p.lbA.array() += shift;
    p.ubA.array() += shift;
    for (int i = 0; i < p.n(); ++i) {
      if (std::isfinite(p.ub(i))) p.ub(i) -= rng.uniform(0.0, 0.05);
    }
    const QpStatus status = once.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA);
    DenseQpSolver fresh(p.n(), p.m());
    ASSERT_EQ(solveProblem(fresh, p), status) << "solve " << s;
    for (int i = 0; i < p.n(); ++i) {
      ASSERT_EQ(once.x()(i), fresh.x()(i)) << "solve " << s << " x(" << i << ")";
      ASSERT_EQ(once.y_bounds()(i), fresh.y_bounds()(i)) << "solve " << s;
    }
    for (int i = 0; i < p.m(); ++i) ASSERT_EQ(once.y_general()(i), fresh.y_general()(i)) << s;
    EXPECT_EQ(once.stats().iterations, fresh.stats().iterations);
    if (status == QpStatus::kOptimal && once.stats().active_constraints > 0) ++with_active;
  }
  EXPECT_GT(with_active, kSolves / 2);
}

using test::AllocationCounter;

TEST(DenseQpSolver, FactorizeAndSolveDoNotAllocate) {
  // A problem whose solve drops constraints on the way, an NMPC-like and an MHE-like one, and an
  // infeasible one: every path of the method; and a warm start from a working set.
  DenseQpSolver finder(kMaxN, kMaxM, randomSetOptions());
  QpProblem with_drops;
  for (int i = 0;; ++i) {
    RandomStream rng(kSeed, "qp/drops/" + std::to_string(i));
    with_drops = testing::makeKktProblem(rng, QpFamily::kMixed, 40, 40, 4.0);
    ASSERT_EQ(solveProblem(finder, with_drops), QpStatus::kOptimal);
    if (finder.stats().iterations > finder.stats().active_constraints + 2) break;
    ASSERT_LT(i, 100) << "no problem with drops found";
  }
  RandomStream rng(kSeed, "qp/alloc");
  const QpProblem nmpc = testing::makeNmpcLikeProblem(rng, 2, 2);
  const QpProblem mhe = testing::makeMheLikeProblem(rng, 4);
  const QpRowData nmpc_rows = DenseQpSolver::analyzeRows(nmpc.A);
  BoxProblem infeasible;
  infeasible.A = Eigen::RowVector2d(1.0, 1.0);
  infeasible.lbA = Eigen::VectorXd::Constant(1, 2.5);
  infeasible.ubA = Eigen::VectorXd::Constant(1, kInf);

  DenseQpSolver solver(kMaxN, kMaxM, randomSetOptions());
  QpOptions deferred_options = randomSetOptions();
  deferred_options.defer_inverse = true;
  DenseQpSolver deferred(kMaxN, kMaxM, deferred_options);
  const QpProblem mhe_free = testing::makeMheLikeProblem(rng, 0);
  // A warm start from the working set of a problem with drops, which it starts from.
  DenseQpSolver warm(kMaxN, kMaxM, randomSetOptions());
  ASSERT_EQ(solveProblem(warm, with_drops), QpStatus::kOptimal);
  std::vector<int> set;
  std::vector<std::int8_t> side;
  for (int c = 0; c < with_drops.n() + with_drops.m(); ++c) {
    if (warm.activeSide(c) == 0) continue;
    set.push_back(c);
    side.push_back(static_cast<std::int8_t>(warm.activeSide(c)));
  }
  set.push_back(0);  // and one more, which it will have to drop or leave out
  side.push_back(static_cast<std::int8_t>(warm.activeSide(0) > 0 ? -1 : 1));
  // Warm-up: anything lazily allocated (gtest, the loader) happens here, not below.
  ASSERT_EQ(solveProblem(solver, with_drops), QpStatus::kOptimal);
  QpStatus s[4], d[3], ws = QpStatus::kNotFactorized;
  int iterations = 0;
  long allocations = 0;
  {
    AllocationCounter counter;
    s[0] = solveProblem(solver, with_drops);
    iterations = solver.stats().iterations;
    s[1] = solveProblem(solver, nmpc);
    if (s[1] == QpStatus::kOptimal) {
      s[1] = solver.solve(nmpc.g, nmpc.lb, nmpc.ub, nmpc.A, nmpc.lbA, nmpc.ubA, &nmpc_rows);
    }
    s[2] = solveProblem(solver, mhe);
    s[3] = infeasible.solve(solver);
    d[0] = solveProblem(deferred, mhe_free);  // L alone, triangular solves
    d[1] = solveProblem(deferred, mhe);       // J0 formed in the solve
    d[2] = solveProblem(deferred, mhe);       // J0 formed in the factorization
    if (warm.factorize(with_drops.H) == QpStatus::kOptimal) {
      warm.prepareWorkingSet(set.data(), side.data(), static_cast<int>(set.size()), with_drops.A);
      ws = warm.solve(with_drops.g, with_drops.lb, with_drops.ub, with_drops.A, with_drops.lbA,
                      with_drops.ubA);
    }
    allocations = counter.stop();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(s[0], QpStatus::kOptimal);
  EXPECT_GT(iterations, 0);
  EXPECT_EQ(s[1], QpStatus::kOptimal);
  EXPECT_EQ(s[2], QpStatus::kOptimal);
  EXPECT_EQ(s[3], QpStatus::kInfeasible);
  for (const QpStatus status : d) EXPECT_EQ(status, QpStatus::kOptimal);
  EXPECT_EQ(ws, QpStatus::kOptimal);
  // The counter does see allocations: a control that must count one.
  {
    AllocationCounter counter;
    Eigen::VectorXd v(100);
    v.setZero();
    EXPECT_GT(counter.stop(), 0);
  }
}

TEST(DenseQpSolver, NmpcAndMheShapedProblemsReachTheirConstructedSolutions) {
  for (int active = 0; active <= 6; ++active) {
    RandomStream rng(kSeed, "qp/shapes/" + std::to_string(active));
    const QpProblem nmpc = testing::makeNmpcLikeProblem(rng, active / 2, active - active / 2);
    const QpProblem mhe = testing::makeMheLikeProblem(rng, active);
    for (const QpProblem* p : {&nmpc, &mhe}) {
      DenseQpSolver solver(p->n(), p->m());
      ASSERT_EQ(solveProblem(solver, *p), QpStatus::kOptimal);
      EXPECT_EQ(solver.stats().active_constraints, active);
      const Eigen::VectorXd x = solver.x();
      EXPECT_LT(infNorm(x - p->x_star), 1e-10 * std::pow(10.0, p->log10_cond));
      const KktResiduals k = residualsOf(solver, *p);
      EXPECT_LT(k.max(), kKktTol) << kktMessage(k);
    }
  }
}

}  // namespace
}  // namespace ft::ocp
