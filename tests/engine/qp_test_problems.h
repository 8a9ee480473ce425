#pragma once
// Test problems for DenseQpSolver: random strictly convex QPs built around a prescribed KKT point
// (so the solution is known), NMPC- and MHE-shaped problems for the benchmark and the allocation
// test, and an independent brute-force solver for small problems.

#include "engine/random.h"

#include <Eigen/Core>

#include <ostream>
#include <string>

namespace ft::ocp::testing {

/// min 1/2 x'Hx + g'x s.t. lb <= x <= ub, lbA <= A x <= ubA, with the KKT point it was built from.
struct QpProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::VectorXd lb;
  Eigen::VectorXd ub;
  Eigen::MatrixXd A;
  Eigen::VectorXd lbA;
  Eigen::VectorXd ubA;
  /// The solution (unique: H is positive definite) and multipliers used to derive g and bounds.
  Eigen::VectorXd x_star;
  Eigen::VectorXd y_bounds_star;
  Eigen::VectorXd y_general_star;
  /// True where the multipliers are unique too (independent active normals, strict
  /// complementarity), so a solver's must equal them.
  bool unique_multipliers = false;
  /// log10 of cond(H).
  double log10_cond = 0.0;
  /// Active constraints at x_star (bounds and rows, weakly active ones included).
  int active_at_solution = 0;

  int n() const { return static_cast<int>(g.size()); }
  int m() const { return static_cast<int>(A.rows()); }
  /// 1/2 x'Hx + g'x.
  double objective(const Eigen::VectorXd& x) const;
  /// One-line description for failure messages.
  std::string describe() const;
};

/// How the active set at the prescribed solution is built.
enum class QpFamily {
  kInactive,        ///< no constraint active: the unconstrained minimum is the solution
  kGeneric,         ///< up to n independent strongly active constraints
  kEquality,        ///< as kGeneric, some of them equalities (lb == ub), bounds and rows
  kOverdetermined,  ///< more strongly active constraints than variables (dependent, degenerate)
  kDependentRows,   ///< active rows that are combinations of other active normals
  kDuplicatedRows,  ///< rows repeated with a positive or negative factor (redundant constraints)
  kWeaklyActive,    ///< active constraints with zero multiplier, many more than n in total
  kMixed,           ///< all of the above in one problem
};
inline constexpr int kQpFamilyCount = 8;
const char* qpFamilyName(QpFamily family);
/// GoogleTest prints a parameter with this (test names and listings show the family's name).
inline void PrintTo(QpFamily family, std::ostream* os) { *os << qpFamilyName(family); }

/// H = Q diag(lambda) Q' with lambda log-spaced over scale * [1, 10^log10_cond] and Q a random
/// orthogonal matrix (QR of a Gaussian matrix, signs fixed).
Eigen::MatrixXd randomSpdMatrix(RandomStream& rng, int n, double log10_cond, double scale);

/// A QP of `family` with n variables, m rows and cond(H) = 10^log10_cond, built by choosing x*,
/// the active set and the multipliers first and deriving g and the bounds from the KKT
/// conditions. Data scales are drawn over two decades each, infinite bounds included.
QpProblem makeKktProblem(RandomStream& rng, QpFamily family, int n, int m, double log10_cond);

/// NMPC-shaped QP (docs/design.md, section 5): 31 variables (15 x (wheel speed, steering rate), one
/// slack), 30 two-sided input bounds and a one-sided slack bound, 15 two-sided steering-angle
/// rows (cumulative sums of the steering rates). `active_bounds` (<= 15) steering-rate bounds and
/// `active_rows` (<= 8) steering-angle rows of the second half are active at the solution.
QpProblem makeNmpcLikeProblem(RandomStream& rng, int active_bounds, int active_rows);

/// MHE-shaped QP: 36 variables, two-sided bounds only, `active_bounds` of them active.
QpProblem makeMheLikeProblem(RandomStream& rng, int active_bounds);

/// Result of bruteForceQp.
struct BruteForceSolution {
  bool feasible = false;
  Eigen::VectorXd x;
  double objective = 0.0;
};

/// Global minimizer by enumeration of every linearly independent active set (each constraint
/// inactive, at its lower or at its upper side): the equality-constrained minimizer of each
/// (null-space method on a QR factorization of the active normals, a primal method unrelated to
/// the solver's) is a candidate, the best feasible candidate is the solution; none feasible means
/// the QP is infeasible. Exponential; for n + m <= 8 or so.
BruteForceSolution bruteForceQp(const QpProblem& problem);

}  // namespace ft::ocp::testing
