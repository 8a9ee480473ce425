#pragma once
// Householder QR of a small fixed-size column-major matrix, and the product Q' r with a vector,
// for the MHE's arrival-cost update (docs/design.md, section 4).
//
// The factorization is the unblocked Householder QR: for every column k the reflector
// H_k = I - tau_k v_k v_k' (v_k = [1; essential_k]) that maps column k's entries k.. onto
// beta_k e_1, beta_k = -sign(c0) ||.||, is formed in place and applied to the trailing columns.
// It takes Eigen's HouseholderQR's operations in Eigen's order (Eigen 3.4, double, packets of two
// doubles without fused multiply-adds: the portable x86-64 build), so the factor, the
// coefficients and Q' r are the same bits; what it saves is the dynamic-size blocks, products and
// reductions that Eigen evaluates for every column of a matrix this small. Three orders of
// summation appear, each a function below:
// - a squared norm, and a dot product of two columns, as Eigen's vectorized reduction sums them
//   (two accumulators of two lanes over blocks of four, then one more pair, the lanes added,
//   the odd entry last);
// - the dot products of the essential part with several trailing columns as Eigen's row-major
//   matrix-vector kernel sums them (one accumulator of two lanes from zero, the lanes added, the
//   odd entry last, added to the zero of the result);
// - with one trailing column, Eigen takes the reduction instead, added to the zero of the result;
//   in a matrix of fewer than eight columns, the reduction for every trailing column, assigned.
// The HouseholderQr tests check the bits against Eigen where Eigen's packets are two doubles
// without FMA (EIGEN_VECTORIZE_SSE2 without AVX or FMA); elsewhere (a native build) the two agree
// to rounding.

#include <cmath>
#include <limits>

namespace ft::ocp::householder {

/// sum_i a[i] b[i], i < n, in the order of Eigen's vectorized reduction (packets of two).
inline double reductionDot(const double* a, const double* b, int n) {
  if (n <= 0) return 0.0;
  if (n < 2) return a[0] * b[0];
  const int end = n / 2 * 2;   // whole packets
  const int end2 = n / 4 * 4;  // whole pairs of packets
  double s0 = a[0] * b[0], s1 = a[1] * b[1];
  if (end > 2) {
    double t0 = a[2] * b[2], t1 = a[3] * b[3];
    for (int i = 4; i < end2; i += 4) {
      s0 = s0 + a[i] * b[i];
      s1 = s1 + a[i + 1] * b[i + 1];
      t0 = t0 + a[i + 2] * b[i + 2];
      t1 = t1 + a[i + 3] * b[i + 3];
    }
    s0 = s0 + t0;
    s1 = s1 + t1;
    if (end > end2) {
      s0 = s0 + a[end2] * b[end2];
      s1 = s1 + a[end2 + 1] * b[end2 + 1];
    }
  }
  double sum = s0 + s1;
  for (int i = end; i < n; ++i) sum = sum + a[i] * b[i];
  return sum;
}

/// sum_i a[i] b[i], i < n, in the order of Eigen's row-major matrix-vector kernel (one packet of
/// two from zero), added to a zero result.
inline double kernelDot(const double* a, const double* b, int n) {
  double s0 = 0.0, s1 = 0.0;
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    s0 = a[i] * b[i] + s0;
    s1 = a[i + 1] * b[i + 1] + s1;
  }
  double sum = s0 + s1;
  for (; i < n; ++i) sum = sum + a[i] * b[i];
  return 0.0 + sum;
}

/// Eigen takes its matrix-vector kernel for the products with the trailing columns when the
/// matrix has at least this many columns (EIGEN_CACHEFRIENDLY_PRODUCT_THRESHOLD), and a
/// coefficient-wise product (the reduction's order, assigned) for fewer.
inline constexpr int kGemvColumns = 8;

/// Unblocked Householder QR in place of the column-major R x C matrix M (leading dimension R,
/// R >= C): R's upper triangle, the essential parts of the reflectors below the diagonal, their
/// coefficients in tau[0..C).
template <int R, int C>
void factorInPlace(double* M, double* tau) {
  static_assert(R >= C && C > 0, "tall or square matrices");
  static_assert(C <= 48, "Eigen blocks the QR of more than 48 columns");
  constexpr double kTiny = std::numeric_limits<double>::min();
  for (int k = 0; k < C; ++k) {
    double* v = M + k * R + k;  // column k from its diagonal: v[0], then the tail
    const int len = R - k;
    const double tail_sq = len == 1 ? 0.0 : reductionDot(v + 1, v + 1, len - 1);
    const double c0 = v[0];
    double beta, t;
    if (tail_sq <= kTiny) {
      t = 0.0;
      beta = c0;
      for (int i = 1; i < len; ++i) v[i] = 0.0;
    } else {
      beta = std::sqrt(c0 * c0 + tail_sq);
      if (c0 >= 0.0) beta = -beta;
      const double d = c0 - beta;
      for (int i = 1; i < len; ++i) v[i] = v[i] / d;
      t = (beta - c0) / beta;
    }
    v[0] = beta;
    tau[k] = t;

    // The reflector on the trailing columns k + 1.., rows k.. (at least two rows where there is
    // a trailing column, as R >= C).
    const int cols = C - k - 1;
    if (cols == 0 || t == 0.0) continue;
    const double* e = v + 1;
    const int n = len - 1;
    double tmp[C];
    for (int j = 0; j < cols; ++j) {
      const double* col = M + (k + 1 + j) * R + k + 1;
      if (C < kGemvColumns)
        tmp[j] = reductionDot(e, col, n);
      else
        tmp[j] = cols == 1 ? 0.0 + reductionDot(e, col, n) : kernelDot(col, e, n);
    }
    double te[R];
    for (int i = 0; i < n; ++i) te[i] = t * e[i];
    for (int j = 0; j < cols; ++j) {
      double* col = M + (k + 1 + j) * R + k;
      const double s = tmp[j] + col[0];
      col[0] = col[0] - t * s;
      for (int i = 0; i < n; ++i) col[1 + i] = col[1 + i] - s * te[i];
    }
  }
}

/// r = Q' r for the R-vector r, with the reflectors of factorInPlace<R, C>(M, tau).
template <int R, int C>
void applyTransposeInPlace(const double* M, const double* tau, double* r) {
  for (int k = 0; k < C; ++k) {
    const int len = R - k;
    const double t = tau[k];
    if (len == 1) {
      r[k] *= 1.0 - t;
      continue;
    }
    if (t == 0.0) continue;
    const double* e = M + k * R + k + 1;
    const int n = len - 1;
    const double s = reductionDot(e, r + k + 1, n) + r[k];
    r[k] = r[k] - t * s;
    for (int i = 0; i < n; ++i) r[k + 1 + i] = r[k + 1 + i] - s * (t * e[i]);
  }
}

}  // namespace ft::ocp::householder
