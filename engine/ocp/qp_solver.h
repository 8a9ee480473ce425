#pragma once
// Dense strictly convex QP solver: the Goldfarb–Idnani dual active-set method
// (docs/design.md, section 6).
//
//   min  1/2 x' H x + g' x
//   s.t. lb  <=  x  <= ub      (n simple bounds, entries may be -inf / +inf)
//        lbA <= A x <= ubA     (m general rows, entries may be -inf / +inf, lbA == ubA: equality)
//
// H is n x n symmetric positive definite. The method (Goldfarb & Idnani 1983, "A numerically stable
// dual method for solving strictly convex quadratic programs", Math. Prog. 27) starts at the
// unconstrained minimum x0 = -H^{-1} g, which is optimal for the dual, and adds the most violated
// constraint at every iteration, dropping active constraints whose multiplier would turn negative
// (the partial, "dual" steps). Splitting into factorize() (preparation: H = L L', J0 = L^{-T}) and
// solve() (feedback: g and the bounds) is the real-time iteration's split
// (docs/design.md, section 6).
//
// Every constraint is "two-sided": it is one constraint that may be active at either of its sides.
// Internally a constraint active at its lower side has normal +a and the bound lb; at its upper
// side the normal -a and the bound -ub, so that every active constraint reads n' x >= b with a
// multiplier u >= 0 (equalities: u of either sign, never dropped; they are added first).
//
// Factorization. GI keep J = L^{-T} Q (Q orthogonal) and an upper-triangular R with
// J' N = [R; 0], N the q active normals. Here J is kept as its two factors: J0 = L^{-T} from the
// preparation phase and Q1, the first q columns of Q, orthonormal. With b = J0' n for a normal n,
// the paper's quantities are
//   d1 = J1' n = Q1' b,   z = J2 J2' n = J0 (b - Q1 d1),   ||d2|| = ||b - Q1 d1||,
// so J2 is never formed. Adding a constraint appends [d1; ||d2||] to R and (b - Q1 d1) / ||d2|| to
// Q1 -- the column the paper's Givens chain on J2 produces -- in about n^2 / 2 + 4 n q flops
// instead of the chain's 6 n (n - q) (some 7x less for the NMPC's 31 variables and two active
// constraints; the feedback solve as a whole is about twice as fast). The projection is repeated
// once when it cancels more than 1 - 1/sqrt(2) of b (Kahan-Parlett "twice is enough"), which
// keeps Q1 orthonormal to rounding. Dropping a constraint restores R's triangle with Givens
// rotations of R's rows and of Q1's columns, as in the paper.
//
// Numerical choices (Powell 1985, "On the quadratic programming algorithm of Goldfarb and Idnani",
// Math. Prog. Study 25): the slack of the constraint being added is recomputed from x at every
// step instead of being updated; the test for "the new normal is linearly dependent on the active
// ones" compares ||d2|| with ||J0||_F ||n||_2, a quantity that scales like the rounding error of
// d2; the full step length is -s / ||d2||^2 (never negative); multipliers that rounding drives
// below zero are clamped.
//
// Costs per iteration (n variables, q active): b is a row of J0 for a bound (O(n)), a triangular
// product for a row (O(n^2 / 2)); the projection O(2 n q) to O(4 n q); z O(n^2 / 2) (O(n (n - c))
// for bound c added to an empty active set); a drop at position k O(6 n (q - k)); choosing the
// next constraint O(m n) for A x, or the sum of the columns' nonzero ranges with the caller's
// QpRowData. J0 is stored together with its transpose so that both triangular products run over
// contiguous columns. No memory is allocated in factorize() or solve(): all workspace is sized in
// the constructor for n <= max_n, m <= max_m. Arguments that are not plain column-major Eigen
// objects or blocks of them are copied by Eigen::Ref at the call site.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace ft::ocp {

/// Outcome of factorize() or solve().
enum class QpStatus {
  kOptimal,            ///< x, y satisfy the KKT conditions to the options' tolerances
  kInfeasible,         ///< no x satisfies the constraints (lb > ub, or a dual ray was found)
  kIterationLimit,     ///< max_iterations adds and drops were not enough
  kNotConvex,          ///< H is not (numerically) positive definite
  kNonFinite,          ///< NaN / Inf in H, g, A, a NaN bound, or a non-finite result
  kInvalidDimensions,  ///< sizes do not match each other or exceed max_n / max_m
  kNotFactorized,      ///< solve() without a successful factorize()
};

/// Human-readable name of a status ("optimal", "infeasible", ...), for logs and test messages.
const char* qpStatusName(QpStatus status);

/// Options of DenseQpSolver. All tolerances are relative (dimensionless).
struct QpOptions {
  /// Iteration cap: every add and every drop of a constraint counts as one iteration.
  int max_iterations = 100;
  /// An inactive constraint counts as violated when it is off by more than
  /// primal_tolerance * max(1, |bound|, ||a||_2 ||x||_2) (a = e_i for a bound).
  double primal_tolerance = 1e-12;
  /// The new normal n is linearly dependent on the active normals when the part of J' n outside
  /// their range is below linear_dependence_tolerance * ||J||_F * ||n||_2.
  double linear_dependence_tolerance = 1e-12;
  /// A dual-direction entry r_j counts as positive (its constraint may be dropped) when
  /// r_j > dual_tolerance * ||r||_inf.
  double dual_tolerance = 1e-12;
  /// H is rejected as not positive definite when a Cholesky pivot falls below
  /// positive_definite_tolerance * H_jj; condition numbers up to about its inverse are accepted.
  double positive_definite_tolerance = 1e-12;
  /// Factorize, and take the triangular products of every solve, with kernels four lanes wide
  /// where the CPU has AVX2 (x86-64 builds); they give the same bits as the baseline kernels,
  /// which `false` forces.
  bool avx2_kernels = true;
  /// factorize() computes L alone, and solve() takes the unconstrained minimum by two triangular
  /// solves with it; J0 = L^{-T} is formed only in a solve that has a constraint to add (an
  /// equality, or a bound or row the unconstrained minimum violates), which then starts over from
  /// J0 and gives the bits it gives without this option. While the solves keep adding
  /// constraints (they tend to stay active from one QP to the next), factorize() forms J0 as
  /// without the option, and the next solve that adds none defers it again. For a caller whose
  /// QPs mostly have no active constraint (the MHE's): it saves the inverse's n^3 / 6
  /// multiply-adds in the preparation, and the first solve of a run of constrained ones pays them.
  bool defer_inverse = false;
};

/// Statistics of the last factorize() or solve().
struct QpStats {
  QpStatus status = QpStatus::kNotFactorized;
  int iterations = 0;          ///< adds plus drops of constraints
  int active_constraints = 0;  ///< size of the final active set (bounds plus rows)
};

/// What solve() can take from a caller whose constraint matrix A stays the same from solve to
/// solve, computed once by DenseQpSolver::analyzeRows(A): the norms of A's rows and, for every
/// column, the range of rows where it is nonzero, so that the products with A skip its zeros.
struct QpRowData {
  Eigen::VectorXd norms;       ///< ||a_i||_2, each summed over its row from the left
  std::vector<int> row_begin;  ///< per column j: A(i, j) == 0 outside [row_begin[j], row_end[j])
  std::vector<int> row_end;
};

/// Goldfarb–Idnani dual active-set solver for small dense strictly convex QPs; see the file
/// comment for the problem and the method. Workspace is allocated once, in the constructor.
class DenseQpSolver {
 public:
  /// Allocates all workspace for up to max_n variables and max_m general rows.
  DenseQpSolver(int max_n, int max_m, QpOptions opts = {});

  /// Preparation phase: H = L L' (Cholesky, reads the lower triangle of H only) and J0 = L^{-T},
  /// the starting point of the J update (with defer_inverse, L alone). Returns kNotConvex when
  /// H is not positive definite, kNonFinite on NaN / Inf anywhere in H, kInvalidDimensions if H
  /// is not square or n > max_n, else kOptimal. Allocation-free.
  QpStatus factorize(const Eigen::Ref<const Eigen::MatrixXd>& H);

  /// Feedback phase: solves the QP of the file comment with the H of the last factorize().
  /// g, lb, ub have size n; A is m x n (m may be 0, then A may be 0 x 0); lbA, ubA have size m.
  /// Allocation-free. On kOptimal x(), y_bounds(), y_general() hold the solution; on kInfeasible
  /// and kIterationLimit they hold the last (dual feasible, primal infeasible) iterate; on input
  /// errors they are zero.
  /// `rows`, when given, is analyzeRows() of this very A (the caller's promise; not checked
  /// beyond its sizes): the solver then skips A's zeros in its products A x and takes the row
  /// norms from it. Each sum keeps its order, so for n < 128, in a build that rounds every
  /// product and sum (the portable one, without fused multiply-adds), the results are the same
  /// bits with or without it. The solver keeps the pointer for the one solve.
  QpStatus solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::VectorXd>& lb,
                 const Eigen::Ref<const Eigen::VectorXd>& ub,
                 const Eigen::Ref<const Eigen::MatrixXd>& A,
                 const Eigen::Ref<const Eigen::VectorXd>& lbA,
                 const Eigen::Ref<const Eigen::VectorXd>& ubA, const QpRowData* rows = nullptr);

  /// Preparation phase, after factorize(): a working set for the next solve() to start from,
  /// constraints c[k] (c < n: bound c, else row c - n of this A, which that solve must be given)
  /// at sides side[k] (+1 lower, -1 upper). Their normals are added to the factorization here
  /// (one dependent on those before it is left out). The next solve takes the minimum with them
  /// held as equalities, drops those whose multipliers come out negative, one at a time, and goes
  /// on with the dual method from there: the solution to the same tolerances, for a working set
  /// near the solution's in few iterations, with other bits than a cold start's. A solve whose
  /// bounds leave one of them infinite, or that has equalities, starts cold. Forms J0 if it is
  /// deferred. Allocation-free.
  void prepareWorkingSet(const int* c, const std::int8_t* side, int count,
                         const Eigen::Ref<const Eigen::MatrixXd>& A);

  /// With defer_inverse: forms J0 now, in the preparation, for a caller that knows its next
  /// solve will have a constraint to add (its bounds hold variables fixed); nothing if this
  /// factorization has it already, or there is none. Allocation-free.
  void formInverse();

  /// The row data of A for solve(). Allocates; call it once, outside the real-time phases.
  static QpRowData analyzeRows(const Eigen::Ref<const Eigen::MatrixXd>& A);

  /// Primal solution, size n.
  Eigen::Ref<const Eigen::VectorXd> x() const { return x_.head(n_); }
  /// Multipliers of the bounds, size n (qpOASES' convention): y > 0 where the lower bound is
  /// active, y < 0 where the upper bound is, 0 where inactive.
  Eigen::Ref<const Eigen::VectorXd> y_bounds() const { return y_bounds_.head(n_); }
  /// Multipliers of the general rows, size m, same sign convention. Stationarity reads
  /// H x + g - y_bounds - A' y_general = 0.
  Eigen::Ref<const Eigen::VectorXd> y_general() const { return y_general_.head(m_); }
  /// Working set of the last solve() for constraint c (c < n: bound c, else row c - n): +1 where
  /// it is active at its lower side, -1 at its upper side, 0 where inactive. The active normals
  /// are linearly independent; equalities that duplicate active ones are satisfied but inactive.
  int activeSide(int c) const { return state_[c]; }
  /// Status, iterations and active-set size of the last call.
  const QpStats& stats() const { return stats_; }
  /// Options in force.
  const QpOptions& options() const { return opts_; }
  /// Workspace sizes.
  int maxVariables() const { return max_n_; }
  int maxRows() const { return max_m_; }

 private:
  // Kind of a constraint in the current solve().
  enum Kind : std::uint8_t { kFree, kInequality, kEquality };

  // Finishes a solve(): multipliers from the active set, the final finiteness check, the stats.
  QpStatus finish(QpStatus status);
  // Ends a solve() on an input error: zero x and multipliers.
  QpStatus fail(QpStatus status);
  // out = J0' v and out = J0 v for n-vectors (triangular, O(n^2 / 2)); out must not alias v.
  // upperTimes may be told that v is zero before entry `first`.
  void lowerTimes(int n, const double* v, double* out) const;
  void upperTimes(int n, const double* v, double* out, int first = 0) const;
  // ax_ = A x, over the nonzero ranges of rows_ when the caller gave them.
  void multiplyA(const Eigen::Ref<const Eigen::MatrixXd>& A);
  // Value a' x of constraint c (c < n: bound c, else row c - n) at the current x.
  double constraintValue(int c, const Eigen::Ref<const Eigen::MatrixXd>& A) const;
  // b = J0' n for the normal n = sign * a_c; returns ||n||_2.
  double loadNormal(int c, int sign, const Eigen::Ref<const Eigen::MatrixXd>& A);
  // Splits b into d1 = Q1' b and w = b - Q1 d1 (orthogonal to Q1); returns ||w|| = ||d2||.
  double project();
  // ||a_i||_2 of row i: the caller's (QpRowData), or every row's computed at the first use in
  // a solve.
  double rowNorm(int i, const Eigen::Ref<const Eigen::MatrixXd>& A);
  // Most violated inactive inequality, or -1 when x is feasible to primal_tolerance.
  int mostViolated(const Eigen::Ref<const Eigen::MatrixXd>& A, int* sign);
  // Adds constraint c at side sign, dropping constraints on the way as the dual steps demand.
  QpStatus addConstraint(int c, int sign, const Eigen::Ref<const Eigen::MatrixXd>& A);
  // Appends the projected normal (d_, w_, ||w||) of constraint c at `sign` to Q1 and R.
  void appendActive(int c, int sign, double d2_norm);
  // The minimum with the q_ active constraints held as equalities, from the unconstrained
  // minimum x_unc_: x_ and the multipliers u_.
  void equalityMinimum(const Eigen::Ref<const Eigen::MatrixXd>& A);
  // Removes active constraint at position k: shifts R's columns, restores its triangle by Givens
  // rotations of R's rows and the same rotations of Q1's columns.
  void dropActive(int k);

  int max_n_;
  int max_m_;
  QpOptions opts_;
  QpStats stats_;

  int n_ = 0;  // variables of the factorized H
  int m_ = 0;  // rows of the current solve
  int q_ = 0;  // active constraints
  bool factorized_ = false;
  bool inverse_formed_ = false;  // J0, J0t and j0_frobenius_ belong to the factorized H
  bool added_last_ = false;      // the last solve added a constraint (defer_inverse's memory)
  int preloaded_ = 0;            // prepareWorkingSet()'s constraints, active_[0..preloaded_)
  bool ax_current_ = false;    // ax_ holds A x for the current x
  double j0_frobenius_ = 0.0;  // ||J0||_F = ||J||_F, the scale of the dependence test

  Eigen::MatrixXd L_;    // Cholesky factor of H (lower)
  Eigen::MatrixXd J0_;   // L^{-T}, upper triangular
  Eigen::MatrixXd J0t_;  // J0' = L^{-1}, lower triangular: both, so that every product with
                         // J0 or J0' is a set of contiguous dot products
  Eigen::MatrixXd Q_;    // first q columns: Q1, orthonormal, J1 = J0 Q1
  Eigen::MatrixXd R_;    // upper triangular, J1' N = R

  Eigen::VectorXd x_;
  Eigen::VectorXd b_;       // J0' n of the constraint being added
  Eigen::VectorXd d_;       // d1 = Q1' b
  Eigen::VectorXd w_;       // b - Q1 d1
  Eigen::VectorXd z_;       // primal step direction J0 w
  Eigen::VectorXd r_;       // R^{-1} d1: the dual step direction
  Eigen::VectorXd u_;       // multipliers of the active constraints, in active order
  Eigen::VectorXd normal_;  // sign * a_c of the row being added, contiguous
  Eigen::VectorXd work_;    // solve(): J0' g, then reprojection coefficients
  Eigen::VectorXd l_inv_diag_;  // 1 / L(k, k), with defer_inverse
  Eigen::VectorXd rot_c_;   // cosines and sines of a drop's Givens rotations
  Eigen::VectorXd rot_s_;
  Eigen::VectorXd x_unc_;            // the unconstrained minimum, for a preloaded working set
  Eigen::VectorXd ax_;               // A x
  Eigen::VectorXd row_norm_;         // ||a_i||_2 of the rows of A, -1 until needed
  const QpRowData* rows_ = nullptr;  // the caller's analysis of A, for the current solve
  Eigen::VectorXd lower_;            // lb then lbA of the current solve
  Eigen::VectorXd upper_;            // ub then ubA of the current solve
  Eigen::VectorXd y_bounds_;
  Eigen::VectorXd y_general_;

  std::vector<int> active_;         // constraint index of active position j
  std::vector<int> active_sign_;    // +1 lower side, -1 upper side
  std::vector<std::int8_t> state_;  // per constraint: 0 inactive, +1 / -1 active at that side
  std::vector<Kind> kind_;
};

}  // namespace ft::ocp
