#include "engine/ocp/qp_solver.h"

#include "engine/ocp/dispatched_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace ft::ocp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Rows handled together by applyChainUp (one vectorized block kept in registers).
constexpr int kRowBlock = 8;
using RowBlock = Eigen::Array<double, kRowBlock, 1>;
using RowBlockMap = Eigen::Map<RowBlock>;

/// A projection that cancels more than this fraction of b is repeated (Kahan-Parlett: twice is
/// enough; 1/sqrt(2) is the classical choice of Daniel, Gragg, Kaufman and Stewart 1976).
constexpr double kReprojectRatio = 0.70710678118654752;

/// Applies the rotations j = lo, lo+1, ..., hi-1, each (col_j, col_{j+1}) <- (c_j col_j +
/// s_j col_{j+1}, c_j col_{j+1} - s_j col_j), in place to columns lo..hi of the first `rows` rows
/// of a column-major matrix with leading dimension ld. Row block by row block the running column
/// stays in registers, so every entry is read and written once for the whole chain.
void applyChainUp(double* M, int ld, int rows, int lo, int hi, const double* c, const double* s) {
  auto col = [&](int j) { return M + static_cast<std::ptrdiff_t>(j) * ld; };
  int i0 = 0;
  for (; i0 + kRowBlock <= rows; i0 += kRowBlock) {
    RowBlock carry = RowBlockMap(col(lo) + i0);
    for (int j = lo; j < hi; ++j) {
      const RowBlock y = RowBlockMap(col(j + 1) + i0);
      RowBlockMap(col(j) + i0) = c[j] * carry + s[j] * y;
      carry = c[j] * y - s[j] * carry;
    }
    RowBlockMap(col(hi) + i0) = carry;
  }
  for (int i = i0; i < rows; ++i) {
    double carry = col(lo)[i];
    for (int j = lo; j < hi; ++j) {
      const double y = col(j + 1)[i];
      col(j)[i] = c[j] * carry + s[j] * y;
      carry = c[j] * y - s[j] * carry;
    }
    col(hi)[i] = carry;
  }
}

/// Plane rotation with c a + s b = h = sqrt(a^2 + b^2) >= 0 and c b - s a = 0, for b != 0;
/// scaled so that neither square can over- or underflow.
struct Givens {
  double c;
  double s;
  double h;
};

Givens makeGivens(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  const double as = a / scale;
  const double bs = b / scale;
  const double h = scale * std::sqrt(as * as + bs * bs);
  return {a / h, b / h, h};
}

/// Whether every entry of M is finite: x * 0 is a NaN exactly when x is a NaN or an Inf, and a
/// NaN stays in a sum. Two lanes at a time and no early exit, a fraction of the cost of a scalar
/// test per entry; four accumulators keep the additions in independent chains (one chain waits
/// for each addition's latency), and the answer does not depend on their order.
bool allFinite(const Eigen::Ref<const Eigen::MatrixXd>& M) {
  using Lane = Eigen::Array2d;
  Lane a0 = Lane::Zero(), a1 = Lane::Zero(), a2 = Lane::Zero(), a3 = Lane::Zero();
  double tail = 0.0;
  const int rows = static_cast<int>(M.rows());
  for (int j = 0; j < M.cols(); ++j) {
    const double* c = M.data() + j * M.outerStride();
    int i = 0;
    for (; i + 8 <= rows; i += 8) {
      a0 += Eigen::Map<const Lane>(c + i) * 0.0;
      a1 += Eigen::Map<const Lane>(c + i + 2) * 0.0;
      a2 += Eigen::Map<const Lane>(c + i + 4) * 0.0;
      a3 += Eigen::Map<const Lane>(c + i + 6) * 0.0;
    }
    for (; i + 2 <= rows; i += 2) a0 += Eigen::Map<const Lane>(c + i) * 0.0;
    for (; i < rows; ++i) tail += c[i] * 0.0;
  }
  const Lane acc = (a0 + a1) + (a2 + a3);
  return acc(0) == 0.0 && acc(1) == 0.0 && tail == 0.0;
}

}  // namespace

const char* qpStatusName(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration limit";
    case QpStatus::kNotConvex:
      return "not convex";
    case QpStatus::kNonFinite:
      return "non-finite";
    case QpStatus::kInvalidDimensions:
      return "invalid dimensions";
    case QpStatus::kNotFactorized:
      return "not factorized";
  }
  return "unknown";
}

DenseQpSolver::DenseQpSolver(int max_n, int max_m, QpOptions opts)
    : max_n_(std::max(0, max_n)),
      max_m_(std::max(0, max_m)),
      opts_(opts),
      L_(Eigen::MatrixXd::Zero(max_n_, max_n_)),
      J0_(Eigen::MatrixXd::Zero(max_n_, max_n_)),
      J0t_(Eigen::MatrixXd::Zero(max_n_, max_n_)),
      Q_(Eigen::MatrixXd::Zero(max_n_, max_n_)),
      R_(Eigen::MatrixXd::Zero(max_n_, max_n_)),
      x_(Eigen::VectorXd::Zero(max_n_)),
      b_(Eigen::VectorXd::Zero(max_n_)),
      d_(Eigen::VectorXd::Zero(max_n_)),
      w_(Eigen::VectorXd::Zero(max_n_)),
      z_(Eigen::VectorXd::Zero(max_n_)),
      r_(Eigen::VectorXd::Zero(max_n_)),
      u_(Eigen::VectorXd::Zero(max_n_)),
      normal_(Eigen::VectorXd::Zero(max_n_)),
      work_(Eigen::VectorXd::Zero(max_n_)),
      l_inv_diag_(Eigen::VectorXd::Zero(max_n_)),
      rot_c_(Eigen::VectorXd::Zero(max_n_)),
      rot_s_(Eigen::VectorXd::Zero(max_n_)),
      x_unc_(Eigen::VectorXd::Zero(max_n_)),
      ax_(Eigen::VectorXd::Zero(max_m_)),
      row_norm_(Eigen::VectorXd::Zero(max_m_)),
      lower_(Eigen::VectorXd::Zero(max_n_ + max_m_)),
      upper_(Eigen::VectorXd::Zero(max_n_ + max_m_)),
      y_bounds_(Eigen::VectorXd::Zero(max_n_)),
      y_general_(Eigen::VectorXd::Zero(max_m_)),
      active_(max_n_, -1),
      active_sign_(max_n_, 0),
      state_(max_n_ + max_m_, 0),
      kind_(max_n_ + max_m_, kFree) {}

QpStatus DenseQpSolver::factorize(const Eigen::Ref<const Eigen::MatrixXd>& H) {
  factorized_ = false;
  q_ = 0;
  preloaded_ = 0;
  m_ = 0;
  stats_ = QpStats{};
  const int n = static_cast<int>(H.rows());
  n_ = (H.cols() == n && n <= max_n_) ? n : 0;
  x_.head(n_).setZero();
  y_bounds_.head(n_).setZero();
  if (n_ != n) return stats_.status = QpStatus::kInvalidDimensions;
  if (!allFinite(H)) return stats_.status = QpStatus::kNonFinite;

  // H = L L' (left-looking Cholesky), J0 = L^{-T} and ||J0||_F^2 (dispatched_kernels.h); with
  // defer_inverse L alone, J0 when a solve needs it.
  inverse_formed_ = false;
  if (opts_.defer_inverse && !added_last_) {
    if (!kernels::cholesky(H.data(), H.outerStride(), n, opts_.positive_definite_tolerance,
                           L_.data(), L_.rows(), l_inv_diag_.data(), opts_.avx2_kernels)) {
      return stats_.status = QpStatus::kNotConvex;
    }
  } else {
    double j0_squared_norm = 0.0;
    const bool ok = kernels::choleskyAndInverse(
        H.data(), H.outerStride(), n, opts_.positive_definite_tolerance, L_.data(), L_.rows(),
        J0_.data(), J0_.rows(), J0t_.data(), J0t_.rows(), &j0_squared_norm, opts_.avx2_kernels);
    if (!ok) return stats_.status = QpStatus::kNotConvex;
    j0_frobenius_ = std::sqrt(j0_squared_norm);
    inverse_formed_ = true;
  }
  factorized_ = true;
  return stats_.status = QpStatus::kOptimal;
}

void DenseQpSolver::formInverse() {
  if (inverse_formed_ || !factorized_) return;
  double j0_squared_norm = 0.0;
  kernels::inverseOfCholesky(L_.data(), L_.rows(), n_, l_inv_diag_.data(), J0_.data(),
                             J0_.rows(), J0t_.data(), J0t_.rows(), &j0_squared_norm,
                             opts_.avx2_kernels);
  j0_frobenius_ = std::sqrt(j0_squared_norm);
  inverse_formed_ = true;
}

QpStatus DenseQpSolver::fail(QpStatus status) {
  q_ = 0;
  x_.head(n_).setZero();
  y_bounds_.head(n_).setZero();
  y_general_.head(m_).setZero();
  stats_.active_constraints = 0;
  stats_.status = status;
  return status;
}

QpStatus DenseQpSolver::finish(QpStatus status) {
  const int n = n_;
  added_last_ = stats_.iterations > 0;
  y_bounds_.head(n).setZero();
  y_general_.head(m_).setZero();
  for (int j = 0; j < q_; ++j) {
    const int c = active_[j];
    const double y = active_sign_[j] * u_(j);
    if (c < n) {
      y_bounds_(c) = y;
    } else {
      y_general_(c - n) = y;
    }
  }
  if (!x_.head(n).allFinite() || !u_.head(q_).allFinite()) status = QpStatus::kNonFinite;
  stats_.active_constraints = q_;
  stats_.status = status;
  return status;
}

// Both products are kernels::triangularTimes (dispatched_bodies.inc says how it runs). `first`:
// the normal of a bound, projected onto an empty active set, is zero above the bound's row.
void DenseQpSolver::lowerTimes(int n, const double* v, double* out) const {
  kernels::triangularTimes(J0t_.data(), J0t_.rows(), n, v, out, true, 0, opts_.avx2_kernels);
}

void DenseQpSolver::upperTimes(int n, const double* v, double* out, int first) const {
  kernels::triangularTimes(J0_.data(), J0_.rows(), n, v, out, false, first, opts_.avx2_kernels);
}

double DenseQpSolver::constraintValue(int c, const Eigen::Ref<const Eigen::MatrixXd>& A) const {
  if (c < n_) return x_(c);
  return A.row(c - n_).dot(x_.head(n_));
}

double DenseQpSolver::loadNormal(int c, int sign, const Eigen::Ref<const Eigen::MatrixXd>& A) {
  const int n = n_;
  const double sg = sign;
  auto b = b_.head(n);
  if (c < n) {
    // J0' e_c is column c of L^{-1}, zero above row c: O(n), the reason bounds are cheap.
    b.head(c).setZero();
    b.tail(n - c) = sg * J0t_.col(c).segment(c, n - c);
    return 1.0;
  }
  normal_.head(n) = sg * A.row(c - n).transpose();
  lowerTimes(n, normal_.data(), b_.data());
  return rowNorm(c - n, A);
}

double DenseQpSolver::project() {
  const int n = n_;
  const int q = q_;
  auto b = b_.head(n);
  auto w = w_.head(n);
  w = b;
  if (q == 0) return w.norm();
  const auto Q1 = Q_.topLeftCorner(n, q);
  auto d1 = d_.head(q);
  d1.noalias() = Q1.transpose() * b;
  w.noalias() -= Q1 * d1;
  const double w_norm = w.norm();
  if (w_norm >= kReprojectRatio * b.norm()) return w_norm;
  auto e = work_.head(q);
  e.noalias() = Q1.transpose() * w;
  d1 += e;
  w.noalias() -= Q1 * e;
  return w.norm();
}

namespace {

// Row norms of A, column by column over contiguous memory (the same sums as one row at a time).
template <class Out>
void rowNormsInto(const Eigen::Ref<const Eigen::MatrixXd>& A, Out&& sq) {
  if (A.cols() == 0) {
    sq.setZero();
    return;
  }
  sq = A.col(0).cwiseAbs2();
  for (Eigen::Index j = 1; j < A.cols(); ++j) sq += A.col(j).cwiseAbs2();
  sq = sq.cwiseSqrt();
}

}  // namespace

QpRowData DenseQpSolver::analyzeRows(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  QpRowData d;
  d.norms.resize(A.rows());
  rowNormsInto(A, d.norms);
  const int m = static_cast<int>(A.rows());
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    int begin = 0, end = m;
    while (begin < m && A(begin, j) == 0.0) ++begin;
    while (end > begin && A(end - 1, j) == 0.0) --end;
    d.row_begin.push_back(begin);
    d.row_end.push_back(end);
  }
  return d;
}

void DenseQpSolver::multiplyA(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  const int m = m_;
  if (m == 0) return;
  if (!rows_) {
    ax_.head(m).noalias() = A * x_.head(n_);
    return;
  }
  // Column by column, each row's sum from the left as Eigen's matrix-vector product takes it
  // below 128 columns (a_i0 x_0 + a_i1 x_1 + ... from +0); the zeros skipped would add zero
  // products, which leave a sum that starts at +0 as it is. (From 128 columns on Eigen sums
  // blocks of columns apart, and a build with fused multiply-adds may round the two apart.)
  ax_.head(m).setZero();
  for (int j = 0; j < n_; ++j) {
    const int begin = rows_->row_begin[j];
    const int count = rows_->row_end[j] - begin;
    if (count > 0) ax_.segment(begin, count) += x_(j) * A.col(j).segment(begin, count);
  }
}

double DenseQpSolver::rowNorm(int i, const Eigen::Ref<const Eigen::MatrixXd>& A) {
  // The first norm a solve needs computes every row's: a violated row is rarely alone (the
  // NMPC's first step violates all its steering rows), and by columns the sums run over
  // contiguous memory.
  if (row_norm_(i) < 0.0) rowNormsInto(A, row_norm_.head(m_));
  return row_norm_(i);
}

int DenseQpSolver::mostViolated(const Eigen::Ref<const Eigen::MatrixXd>& A, int* sign) {
  const int n = n_;
  const int m = m_;
  if (!ax_current_) multiplyA(A);
  ax_current_ = true;
  double x_norm = -1.0;
  int best = -1;
  double best_score = 0.0;
  // Most constraints hold, so the bound test comes first; free ones never fail it, active and
  // equality ones are excluded only when they do.
  auto consider = [&](int c, double v) {
    const double lo = lower_(c);
    const double hi = upper_(c);
    if (!(v < lo || v > hi) || kind_[c] != kInequality || state_[c] != 0) return;
    const int side = v < lo ? 1 : -1;
    const double bound = v < lo ? lo : hi;
    const double violation = std::abs(v - bound);
    // The tolerance's last term needs norms; most violations at rounding level are already
    // below the first two.
    const double tol_bound = opts_.primal_tolerance * std::max(1.0, std::abs(bound));
    if (violation <= tol_bound) return;
    if (x_norm < 0.0) x_norm = x_.head(n).norm();
    const double a_norm = c < n ? 1.0 : rowNorm(c - n, A);
    if (violation <= opts_.primal_tolerance * a_norm * x_norm) return;
    // Distance to the constraint's hyperplane; a zero row that is violated comes first.
    const double score = a_norm > 0.0 ? violation / a_norm : kInf;
    if (score > best_score) {
      best_score = score;
      best = c;
      *sign = side;
    }
  };
  for (int c = 0; c < n; ++c) consider(c, x_(c));
  for (int r = 0; r < m; ++r) consider(n + r, ax_(r));
  return best;
}

void DenseQpSolver::dropActive(int k) {
  const int q = q_;
  state_[active_[k]] = 0;
  for (int j = k; j + 1 < q; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    active_[j] = active_[j + 1];
    active_sign_[j] = active_sign_[j + 1];
    u_(j) = u_(j + 1);
  }
  // R is now upper Hessenberg from column k on; rotations of rows (j, j+1) restore the triangle.
  // The same rotations act on columns (j, j+1) of Q1, in one pass over Q1 at the end; its
  // column q-1 then leaves the active range.
  for (int j = k; j + 1 < q; ++j) {
    const double b = R_(j + 1, j);
    if (b == 0.0) {
      rot_c_(j) = 1.0;
      rot_s_(j) = 0.0;
      continue;
    }
    const Givens G = makeGivens(R_(j, j), b);
    rot_c_(j) = G.c;
    rot_s_(j) = G.s;
    R_(j, j) = G.h;
    R_(j + 1, j) = 0.0;
    for (int l = j + 1; l + 1 < q; ++l) {
      const double rj = R_(j, l);
      const double rj1 = R_(j + 1, l);
      R_(j, l) = G.c * rj + G.s * rj1;
      R_(j + 1, l) = G.c * rj1 - G.s * rj;
    }
  }
  if (k + 1 < q) {
    applyChainUp(Q_.data(), static_cast<int>(Q_.rows()), n_, k, q - 1, rot_c_.data(),
                 rot_s_.data());
  }
  --q_;
}

QpStatus DenseQpSolver::addConstraint(int c, int sign, const Eigen::Ref<const Eigen::MatrixXd>& A) {
  const int n = n_;
  const double normal_norm = loadNormal(c, sign, A);
  // The constraint in the form n' x >= bound.
  const double bound = sign > 0 ? lower_(c) : -upper_(c);
  double u_new = 0.0;
  for (;;) {
    if (stats_.iterations >= opts_.max_iterations) return QpStatus::kIterationLimit;
    ++stats_.iterations;
    const int q = q_;
    const double d2_norm = project();
    const bool dependent =
        q >= n || d2_norm <= opts_.linear_dependence_tolerance * j0_frobenius_ * normal_norm;

    // Dual direction r = R^{-1} d1 by column-oriented back substitution.
    auto r = r_.head(q);
    r = d_.head(q);
    for (int i = q - 1; i >= 0; --i) {
      r(i) /= R_(i, i);
      r.head(i) -= r(i) * R_.col(i).head(i);
    }

    // Partial (dual) step: the largest t keeping the inequality multipliers u - t r >= 0.
    double t1 = kInf;
    int drop = -1;
    if (q > 0) {
      const double threshold = opts_.dual_tolerance * r.cwiseAbs().maxCoeff();
      for (int j = 0; j < q; ++j) {
        if (kind_[active_[j]] == kEquality || !(r(j) > threshold)) continue;
        const double ratio = u_(j) / r(j);
        if (ratio < t1) {
          t1 = ratio;
          drop = j;
        }
      }
    }

    // Slack of the constraint being added, recomputed from x (negative while violated).
    const double slack = sign * constraintValue(c, A) - bound;
    double t;
    bool full_step;
    if (dependent) {
      if (drop < 0) {
        // No primal direction and no multiplier bounds the dual step: a dual ray, unless this
        // is an equality consistent with the ones already active.
        const double tol = opts_.primal_tolerance *
                           std::max({1.0, std::abs(bound), normal_norm * x_.head(n).norm()});
        if (kind_[c] == kEquality && std::abs(slack) <= tol) return QpStatus::kOptimal;
        return QpStatus::kInfeasible;
      }
      t = t1;
      full_step = false;
    } else {
      const double t2 = std::max(0.0, -slack) / (d2_norm * d2_norm);
      full_step = t2 <= t1;
      t = full_step ? t2 : t1;
      // Primal step along z = J2 J2' n = J0 w.
      auto z = z_.head(n);
      // w = b while nothing is active, and b of a bound is zero above the bound's row.
      upperTimes(n, w_.data(), z_.data(), q == 0 && c < n ? c : 0);
      x_.head(n) += t * z;
      ax_current_ = false;
    }
    u_.head(q) -= t * r;
    u_new += t;
    for (int j = 0; j < q; ++j) {
      if (kind_[active_[j]] != kEquality && u_(j) < 0.0) u_(j) = 0.0;
    }

    if (full_step) {
      appendActive(c, sign, d2_norm);
      u_(q) = u_new;
      state_[c] = static_cast<std::int8_t>(sign);
      return QpStatus::kOptimal;
    }
    u_(drop) = 0.0;
    dropActive(drop);
  }
}

void DenseQpSolver::appendActive(int c, int sign, double d2_norm) {
  const int q = q_;
  R_.col(q).head(q) = d_.head(q);
  R_(q, q) = d2_norm;
  Q_.col(q).head(n_) = w_.head(n_) / d2_norm;
  active_[q] = c;
  active_sign_[q] = sign;
  ++q_;
}

void DenseQpSolver::prepareWorkingSet(const int* c, const std::int8_t* side, int count,
                                      const Eigen::Ref<const Eigen::MatrixXd>& A) {
  preloaded_ = 0;
  q_ = 0;
  if (!factorized_) return;
  formInverse();
  const int n = n_;
  for (int k = 0; k < count && q_ < n; ++k) {
    const int ck = c[k];
    const int sign = side[k] > 0 ? 1 : -1;
    if (ck < 0 || (ck >= n && (ck - n >= A.rows() || A.cols() != n))) continue;
    double normal_norm = 1.0;
    if (ck < n) {
      loadNormal(ck, sign, A);
    } else {
      normal_.head(n) = sign * A.row(ck - n).transpose();
      lowerTimes(n, normal_.data(), b_.data());
      normal_norm = A.row(ck - n).norm();
    }
    const double d2_norm = project();
    if (d2_norm <= opts_.linear_dependence_tolerance * j0_frobenius_ * normal_norm) continue;
    appendActive(ck, sign, d2_norm);
  }
  preloaded_ = q_;
  q_ = 0;
}

void DenseQpSolver::equalityMinimum(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  const int n = n_, q = q_;
  // e = b - N' x_unc; v = R^{-T} e; u = R^{-1} v; x = x_unc + J0 Q1 v (J0' N = Q1 R).
  x_.head(n) = x_unc_.head(n);
  auto v = r_.head(q);
  for (int j = 0; j < q; ++j) {
    const int c = active_[j];
    const int sign = active_sign_[j];
    const double bound = sign > 0 ? lower_(c) : -upper_(c);
    v(j) = bound - sign * constraintValue(c, A);
  }
  for (int i = 0; i < q; ++i) {
    v(i) -= R_.col(i).head(i).dot(v.head(i));
    v(i) /= R_(i, i);
  }
  work_.head(n).noalias() = Q_.topLeftCorner(n, q) * v;
  upperTimes(n, work_.data(), z_.data());
  x_.head(n) += z_.head(n);
  auto u = u_.head(q);
  u = v;
  for (int i = q - 1; i >= 0; --i) {
    u(i) /= R_(i, i);
    u.head(i) -= u(i) * R_.col(i).head(i);
  }
  ax_current_ = false;
}

QpStatus DenseQpSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& g,
                              const Eigen::Ref<const Eigen::VectorXd>& lb,
                              const Eigen::Ref<const Eigen::VectorXd>& ub,
                              const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::VectorXd>& lbA,
                              const Eigen::Ref<const Eigen::VectorXd>& ubA, const QpRowData* rows) {
  q_ = 0;
  const int preloaded = preloaded_;
  preloaded_ = 0;
  rows_ = nullptr;
  stats_ = QpStats{QpStatus::kOptimal, 0, 0};
  const int m = static_cast<int>(A.rows());
  m_ = m <= max_m_ ? m : 0;
  if (!factorized_) return fail(QpStatus::kNotFactorized);
  const int n = n_;
  if (g.size() != n || lb.size() != n || ub.size() != n || m > max_m_ || lbA.size() != m ||
      ubA.size() != m || (m > 0 && A.cols() != n) ||
      (rows && (rows->norms.size() != m || static_cast<int>(rows->row_begin.size()) != n ||
                static_cast<int>(rows->row_end.size()) != n))) {
    return fail(QpStatus::kInvalidDimensions);
  }

  bool nan_bound = false;
  bool empty_range = false;
  bool equality = false;
  for (int c = 0; c < n + m; ++c) {
    const double lo = c < n ? lb(c) : lbA(c - n);
    const double hi = c < n ? ub(c) : ubA(c - n);
    nan_bound = nan_bound || std::isnan(lo) || std::isnan(hi);
    empty_range = empty_range || lo > hi || lo == kInf || hi == -kInf;
    lower_(c) = lo;
    upper_(c) = hi;
    state_[c] = 0;
    kind_[c] = lo == hi ? kEquality : (lo == -kInf && hi == kInf ? kFree : kInequality);
    equality = equality || kind_[c] == kEquality;
  }
  if (nan_bound) return fail(QpStatus::kNonFinite);

  // Row norms: the caller's, or computed when first needed (violated rows, rows being added).
  rows_ = rows;
  if (rows) {
    row_norm_.head(m) = rows->norms;
  } else {
    row_norm_.head(m).setConstant(-1.0);
  }

  // Unconstrained minimum x0. A NaN or Inf in g reaches x0, one in A reaches A x0 (x0 finite):
  // checking those n + m numbers checks the n + m n inputs.
  auto x = x_.head(n);
  auto unconstrainedMinimum = [&](bool by_j0) {
    if (by_j0) {
      // x0 = -J0 (J0' g), two triangular products: their residual H x0 + g is about
      // sqrt(cond(H)) times smaller than that of a product with an explicit H^{-1}.
      lowerTimes(n, g.data(), work_.data());
      work_.head(n) = -work_.head(n);
      upperTimes(n, work_.data(), x_.data());
    } else {
      // Without J0 (defer_inverse): x0 = -L^{-T} (L^{-1} g) by two triangular solves.
      kernels::choleskySolve(L_.data(), L_.rows(), n, l_inv_diag_.data(), g.data(),
                             work_.data(), x_.data(), opts_.avx2_kernels);
      x = -x;
    }
    multiplyA(A);
    ax_current_ = true;
    return x.allFinite() && ax_.head(m).allFinite();
  };
  if (!inverse_formed_) {
    // If L's minimum breaks nothing it is the solution; else J0 is formed and the solve starts
    // over from J0's minimum, as without the option.
    if (!unconstrainedMinimum(false)) return fail(QpStatus::kNonFinite);
    if (empty_range) return fail(QpStatus::kInfeasible);
    int side = 0;
    if (!equality && mostViolated(A, &side) < 0) return finish(QpStatus::kOptimal);
    formInverse();
  }
  if (!unconstrainedMinimum(true)) return fail(QpStatus::kNonFinite);
  if (empty_range) return fail(QpStatus::kInfeasible);

  // A preloaded working set: the minimum on it, then drops of negative multipliers until the
  // point is dual feasible, the dual method's start.
  bool warm = preloaded > 0 && !equality;
  for (int j = 0; warm && j < preloaded; ++j) {
    const int c = active_[j];
    warm = c < n + m && kind_[c] == kInequality &&
           std::isfinite(active_sign_[j] > 0 ? lower_(c) : upper_(c));
  }
  if (warm) {
    x_unc_.head(n) = x_.head(n);
    q_ = preloaded;
    for (int j = 0; j < q_; ++j) state_[active_[j]] = static_cast<std::int8_t>(active_sign_[j]);
    for (;;) {
      equalityMinimum(A);
      int worst = -1;
      for (int j = 0; j < q_; ++j) {
        if (u_(j) < 0.0 && (worst < 0 || u_(j) < u_(worst))) worst = j;
      }
      if (worst < 0) break;
      if (stats_.iterations >= opts_.max_iterations) return finish(QpStatus::kIterationLimit);
      ++stats_.iterations;
      dropActive(worst);
    }
    if (!x_.head(n).allFinite()) return fail(QpStatus::kNonFinite);
  }

  // Equalities first: while only equalities are active no dual step can drop anything.
  for (int c = 0; c < n + m; ++c) {
    if (kind_[c] != kEquality) continue;
    const int side = constraintValue(c, A) > lower_(c) ? -1 : 1;
    const QpStatus status = addConstraint(c, side, A);
    if (status != QpStatus::kOptimal) return finish(status);
  }
  for (;;) {
    int side = 0;
    const int p = mostViolated(A, &side);
    if (p < 0) return finish(QpStatus::kOptimal);
    const QpStatus status = addConstraint(p, side, A);
    if (status != QpStatus::kOptimal) return finish(status);
  }
}

}  // namespace ft::ocp
