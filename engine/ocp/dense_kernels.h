#pragma once
// Small dense kernels shared by the condensing and the QP factorization: elementwise updates of
// one contiguous column by a few others, two lanes at a time through Eigen's packets (unaligned
// loads, no peeling for alignment, one scalar step at the end). Each entry is computed by the same
// expression as a scalar loop would, so the lanes change no rounding. The columns are short
// (tens of entries) and many, so the loop overhead of a general vectorized loop would dominate.

#include <Eigen/Core>

namespace ft::ocp::kernels {

using Lane = Eigen::Array2d;
using LaneMap = Eigen::Map<Lane>;
using ConstLaneMap = Eigen::Map<const Lane>;

/// y[i] += v0 c0[i] + v1 c1[i] + v2 c2[i] + v3 c3[i] for i in [lo, hi).
inline void addCombination4(double* y, const double* c0, const double* c1, const double* c2,
                            const double* c3, double v0, double v1, double v2, double v3, int lo,
                            int hi) {
  int i = lo;
  for (; i + 2 <= hi; i += 2) {
    LaneMap(y + i) += v0 * ConstLaneMap(c0 + i) + v1 * ConstLaneMap(c1 + i) +
                      v2 * ConstLaneMap(c2 + i) + v3 * ConstLaneMap(c3 + i);
  }
  if (i < hi) y[i] += v0 * c0[i] + v1 * c1[i] + v2 * c2[i] + v3 * c3[i];
}

/// y[i] -= v0 c0[i] + v1 c1[i] + v2 c2[i] + v3 c3[i] for i in [lo, hi).
inline void subCombination4(double* y, const double* c0, const double* c1, const double* c2,
                            const double* c3, double v0, double v1, double v2, double v3, int lo,
                            int hi) {
  int i = lo;
  for (; i + 2 <= hi; i += 2) {
    LaneMap(y + i) -= v0 * ConstLaneMap(c0 + i) + v1 * ConstLaneMap(c1 + i) +
                      v2 * ConstLaneMap(c2 + i) + v3 * ConstLaneMap(c3 + i);
  }
  if (i < hi) y[i] -= v0 * c0[i] + v1 * c1[i] + v2 * c2[i] + v3 * c3[i];
}

/// y[i] += v c[i] for i in [lo, hi).
inline void addScaled(double* y, const double* c, double v, int lo, int hi) {
  int i = lo;
  for (; i + 2 <= hi; i += 2) LaneMap(y + i) += v * ConstLaneMap(c + i);
  if (i < hi) y[i] += v * c[i];
}

/// y[i] = x[i] for i in [lo, hi).
inline void copy(double* y, const double* x, int lo, int hi) {
  int i = lo;
  for (; i + 2 <= hi; i += 2) LaneMap(y + i) = ConstLaneMap(x + i);
  if (i < hi) y[i] = x[i];
}

/// y[i] *= v for i in [lo, hi).
inline void scale(double* y, double v, int lo, int hi) {
  int i = lo;
  for (; i + 2 <= hi; i += 2) LaneMap(y + i) *= v;
  if (i < hi) y[i] *= v;
}

/// y[i] -= v c[i] for i in [lo, hi).
inline void subScaled(double* y, const double* c, double v, int lo, int hi) {
  int i = lo;
  for (; i + 2 <= hi; i += 2) LaneMap(y + i) -= v * ConstLaneMap(c + i);
  if (i < hi) y[i] -= v * c[i];
}

/// The rows of the nz x nz A that are not unit rows, in increasing order, into `dense`; returns
/// their count. At holds A transposed (column-major: row r of A is At[nz r .. nz r + nz - 1]);
/// an entry compares as `!=` does (a NaN makes its row dense, -0 equals 0).
template <int NZ>
inline int nonUnitRows(const double* At, int* dense) {
  int nd = 0;
  for (int r = 0; r < NZ; ++r) {
    for (int l = 0; l < NZ; ++l) {
      if (At[NZ * r + l] != (l == r ? 1.0 : 0.0)) {
        dense[nd++] = r;
        break;
      }
    }
  }
  return nd;
}

/// z += G w over the first `cols` columns of the nz-row column-major G: each row's sum taken in
/// column order from +0, s_r = G(r, c) w_c + s_r, and then z_r = z_r + s_r.
template <int NZ>
inline void addColumns(const double* G, int cols, const double* w, double* z) {
  double s[NZ] = {};
  for (int c = 0; c < cols; ++c) {
    const double wc = w[c];
    for (int r = 0; r < NZ; ++r) s[r] = G[NZ * c + r] * wc + s[r];
  }
  for (int r = 0; r < NZ; ++r) z[r] = z[r] + s[r];
}

}  // namespace ft::ocp::kernels
