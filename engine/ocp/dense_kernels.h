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

}  // namespace ft::ocp::kernels
