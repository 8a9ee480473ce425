#include "engine/ocp/dispatched_kernels.h"

#include <cmath>

#include "engine/ocp/dense_kernels.h"

#include "engine/avx2_target.h"

namespace ft::ocp::kernels {
namespace {

namespace baseline {
namespace K = ::ft::ocp::kernels;
#include "engine/ocp/dispatched_bodies.inc"
}  // namespace baseline

// One column's dense rows of kernels::propagateUnitRows6 (the remainder of both paths).
inline void propagateColumn6(const double* At, const int* dense, int nd, const double* g,
                             double* o) {
  for (int d = 0; d < nd; ++d) {
    const int r = dense[d];
    const double* a = At + 6 * r;
    o[r] =
        (a[0] * g[0] + (a[2] * g[2] + a[4] * g[4])) + (a[1] * g[1] + (a[3] * g[3] + a[5] * g[5]));
  }
}

namespace baseline {
int nonUnitRows6(const double* At, int* dense) { return K::nonUnitRows<6>(At, dense); }

// Two columns a lane pair; the six entries of a pair are loaded once for all dense rows.
void propagateUnitRows6(const double* At, const int* dense, int nd, const double* G, double* Gn,
                        int k) {
  for (int i = 0; i < 6 * k; ++i) Gn[i] = G[i];
  int c = 0;
  for (; c + 2 <= k; c += 2) {
    const double* g0 = G + 6 * c;
    const double* g1 = g0 + 6;
    double* o0 = Gn + 6 * c;
    double* o1 = o0 + 6;
    const Lane x0(g0[0], g1[0]), x1(g0[1], g1[1]), x2(g0[2], g1[2]), x3(g0[3], g1[3]),
        x4(g0[4], g1[4]), x5(g0[5], g1[5]);
    for (int d = 0; d < nd; ++d) {
      const int r = dense[d];
      const double* a = At + 6 * r;
      const Lane v = (a[0] * x0 + (a[2] * x2 + a[4] * x4)) + (a[1] * x1 + (a[3] * x3 + a[5] * x5));
      o0[r] = v(0);
      o1[r] = v(1);
    }
  }
  for (; c < k; ++c) propagateColumn6(At, dense, nd, G + 6 * c, Gn + 6 * c);
}

void addColumns6(const double* G, int cols, const double* w, double* z) {
  K::addColumns<6>(G, cols, w, z);
}

void mirrorLower(double* H, std::ptrdiff_t ldh, int n) {
  for (int j = 1; j < n; ++j)
    for (int i = 0; i < j; ++i) H[i + j * ldh] = H[j + i * ldh];
}
}  // namespace baseline

#if FT_AVX2_KERNELS
// AVX2 without FMA: every product and every sum is rounded as in the two-lane kernels, in the
// same order, so both paths give the same bits; the remainders of four lanes take two lanes,
// then one, with the same expressions.
FT_BEGIN_AVX2_TARGET
namespace avx2 {
namespace K {

inline void copy(double* y, const double* x, int lo, int hi) {
  int i = lo;
  for (; i + 4 <= hi; i += 4) _mm256_storeu_pd(y + i, _mm256_loadu_pd(x + i));
  for (; i < hi; ++i) y[i] = x[i];
}

inline void scale(double* y, double v, int lo, int hi) {
  const __m256d a = _mm256_set1_pd(v);
  int i = lo;
  for (; i + 4 <= hi; i += 4) _mm256_storeu_pd(y + i, _mm256_mul_pd(_mm256_loadu_pd(y + i), a));
  for (; i < hi; ++i) y[i] *= v;
}

/// y[i] -= v c[i] (subtract) or y[i] += v c[i] for i in [lo, hi).
inline void updateScaled(bool subtract, double* y, const double* c, double v, int lo, int hi) {
  const __m256d a = _mm256_set1_pd(v);
  int i = lo;
  for (; i + 4 <= hi; i += 4) {
    const __m256d y4 = _mm256_loadu_pd(y + i), t = _mm256_mul_pd(a, _mm256_loadu_pd(c + i));
    _mm256_storeu_pd(y + i, subtract ? _mm256_sub_pd(y4, t) : _mm256_add_pd(y4, t));
  }
  if (i + 2 <= hi) {
    const __m128d y2 = _mm_loadu_pd(y + i),
                  t = _mm_mul_pd(_mm256_castpd256_pd128(a), _mm_loadu_pd(c + i));
    _mm_storeu_pd(y + i, subtract ? _mm_sub_pd(y2, t) : _mm_add_pd(y2, t));
    i += 2;
  }
  if (i < hi) y[i] = subtract ? y[i] - v * c[i] : y[i] + v * c[i];
}

/// y[i] -= (subtract) or += v0 c0[i] + v1 c1[i] + v2 c2[i] + v3 c3[i] for i in [lo, hi), the
/// sum taken left to right as in kernels::subCombination4 and kernels::addCombination4.
inline void updateCombination4(bool subtract, double* y, const double* c0, const double* c1,
                               const double* c2, const double* c3, double v0, double v1, double v2,
                               double v3, int lo, int hi) {
  const __m256d a0 = _mm256_set1_pd(v0), a1 = _mm256_set1_pd(v1), a2 = _mm256_set1_pd(v2),
                a3 = _mm256_set1_pd(v3);
  int i = lo;
  for (; i + 4 <= hi; i += 4) {
    __m256d t = _mm256_mul_pd(a0, _mm256_loadu_pd(c0 + i));
    t = _mm256_add_pd(t, _mm256_mul_pd(a1, _mm256_loadu_pd(c1 + i)));
    t = _mm256_add_pd(t, _mm256_mul_pd(a2, _mm256_loadu_pd(c2 + i)));
    t = _mm256_add_pd(t, _mm256_mul_pd(a3, _mm256_loadu_pd(c3 + i)));
    const __m256d y4 = _mm256_loadu_pd(y + i);
    _mm256_storeu_pd(y + i, subtract ? _mm256_sub_pd(y4, t) : _mm256_add_pd(y4, t));
  }
  if (i + 2 <= hi) {
    __m128d t = _mm_mul_pd(_mm256_castpd256_pd128(a0), _mm_loadu_pd(c0 + i));
    t = _mm_add_pd(t, _mm_mul_pd(_mm256_castpd256_pd128(a1), _mm_loadu_pd(c1 + i)));
    t = _mm_add_pd(t, _mm_mul_pd(_mm256_castpd256_pd128(a2), _mm_loadu_pd(c2 + i)));
    t = _mm_add_pd(t, _mm_mul_pd(_mm256_castpd256_pd128(a3), _mm_loadu_pd(c3 + i)));
    const __m128d y2 = _mm_loadu_pd(y + i);
    _mm_storeu_pd(y + i, subtract ? _mm_sub_pd(y2, t) : _mm_add_pd(y2, t));
    i += 2;
  }
  if (i < hi) {
    const double t = v0 * c0[i] + v1 * c1[i] + v2 * c2[i] + v3 * c3[i];
    y[i] = subtract ? y[i] - t : y[i] + t;
  }
}

inline void subScaled(double* y, const double* c, double v, int lo, int hi) {
  updateScaled(true, y, c, v, lo, hi);
}
inline void addScaled(double* y, const double* c, double v, int lo, int hi) {
  updateScaled(false, y, c, v, lo, hi);
}
inline void subCombination4(double* y, const double* c0, const double* c1, const double* c2,
                            const double* c3, double v0, double v1, double v2, double v3, int lo,
                            int hi) {
  updateCombination4(true, y, c0, c1, c2, c3, v0, v1, v2, v3, lo, hi);
}
inline void addCombination4(double* y, const double* c0, const double* c1, const double* c2,
                            const double* c3, double v0, double v1, double v2, double v3, int lo,
                            int hi) {
  updateCombination4(false, y, c0, c1, c2, c3, v0, v1, v2, v3, lo, hi);
}

}  // namespace K
#include "engine/ocp/dispatched_bodies.inc"

// Each row of A against the identity's, four entries and two at a time (unordered compare, as
// `!=`).
int nonUnitRows6(const double* At, int* dense) {
  alignas(32) static constexpr double kIdentity[36] = {1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0,
                                                       0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0,
                                                       0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1};
  int nd = 0;
  for (int r = 0; r < 6; ++r) {
    const double* a = At + 6 * r;
    const double* e = kIdentity + 6 * r;
    const int differ =
        _mm256_movemask_pd(_mm256_cmp_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(e), _CMP_NEQ_UQ)) |
        _mm_movemask_pd(_mm_cmpneq_pd(_mm_loadu_pd(a + 4), _mm_loadu_pd(e + 4)));
    if (differ != 0) dense[nd++] = r;
  }
  return nd;
}

// Four columns a lane quad, then a pair, then one: the 6 x 4 block of G is transposed in
// registers from pairs of rows, the coefficients are broadcast once for all columns.
void propagateUnitRows6(const double* At, const int* dense, int nd, const double* G, double* Gn,
                        int k) {
  K::copy(Gn, G, 0, 6 * k);
  __m256d a[6][6];
  for (int d = 0; d < nd; ++d)
    for (int l = 0; l < 6; ++l) a[d][l] = _mm256_set1_pd(At[6 * dense[d] + l]);
  int c = 0;
  for (; c + 4 <= k; c += 4) {
    const double* g0 = G + 6 * c;
    __m256d x[6];
    for (int l = 0; l < 6; l += 2) {
      // (g0[l], g0[l+1], g2[l], g2[l+1]) and (g1[l], g1[l+1], g3[l], g3[l+1])
      const __m256d p = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(g0 + l)),
                                             _mm_loadu_pd(g0 + 12 + l), 1);
      const __m256d q = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(g0 + 6 + l)),
                                             _mm_loadu_pd(g0 + 18 + l), 1);
      x[l] = _mm256_unpacklo_pd(p, q);
      x[l + 1] = _mm256_unpackhi_pd(p, q);
    }
    double* o = Gn + 6 * c;
    for (int d = 0; d < nd; ++d) {
      const __m256d* ad = a[d];
      const __m256d v = _mm256_add_pd(
          _mm256_add_pd(_mm256_mul_pd(ad[0], x[0]),
                        _mm256_add_pd(_mm256_mul_pd(ad[2], x[2]), _mm256_mul_pd(ad[4], x[4]))),
          _mm256_add_pd(_mm256_mul_pd(ad[1], x[1]),
                        _mm256_add_pd(_mm256_mul_pd(ad[3], x[3]), _mm256_mul_pd(ad[5], x[5]))));
      const int r = dense[d];
      const __m128d lo = _mm256_castpd256_pd128(v), hi = _mm256_extractf128_pd(v, 1);
      _mm_storel_pd(o + r, lo);
      _mm_storeh_pd(o + 6 + r, lo);
      _mm_storel_pd(o + 12 + r, hi);
      _mm_storeh_pd(o + 18 + r, hi);
    }
  }
  for (; c + 2 <= k; c += 2) {
    const double* g0 = G + 6 * c;
    __m128d x[6];
    for (int l = 0; l < 6; l += 2) {
      const __m128d p = _mm_loadu_pd(g0 + l), q = _mm_loadu_pd(g0 + 6 + l);
      x[l] = _mm_unpacklo_pd(p, q);
      x[l + 1] = _mm_unpackhi_pd(p, q);
    }
    double* o = Gn + 6 * c;
    for (int d = 0; d < nd; ++d) {
      __m128d ad[6];
      for (int l = 0; l < 6; ++l) ad[l] = _mm256_castpd256_pd128(a[d][l]);
      const __m128d v =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(ad[0], x[0]),
                                _mm_add_pd(_mm_mul_pd(ad[2], x[2]), _mm_mul_pd(ad[4], x[4]))),
                     _mm_add_pd(_mm_mul_pd(ad[1], x[1]),
                                _mm_add_pd(_mm_mul_pd(ad[3], x[3]), _mm_mul_pd(ad[5], x[5]))));
      const int r = dense[d];
      _mm_storel_pd(o + r, v);
      _mm_storeh_pd(o + 6 + r, v);
    }
  }
  for (; c < k; ++c) propagateColumn6(At, dense, nd, G + 6 * c, Gn + 6 * c);
}

// Rows 0-3 on four lanes, rows 4-5 on two.
void addColumns6(const double* G, int cols, const double* w, double* z) {
  __m256d s4 = _mm256_setzero_pd();
  __m128d s2 = _mm_setzero_pd();
  for (int c = 0; c < cols; ++c) {
    const __m256d wc = _mm256_set1_pd(w[c]);
    const double* g = G + 6 * c;
    s4 = _mm256_add_pd(_mm256_mul_pd(_mm256_loadu_pd(g), wc), s4);
    s2 = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(g + 4), _mm256_castpd256_pd128(wc)), s2);
  }
  _mm256_storeu_pd(z, _mm256_add_pd(_mm256_loadu_pd(z), s4));
  _mm_storeu_pd(z + 4, _mm_add_pd(_mm_loadu_pd(z + 4), s2));
}

// The 4 x 4 blocks strictly below the diagonal blocks transposed in registers; the diagonal
// blocks and the columns past the last whole block of four entry by entry.
void mirrorLower(double* H, std::ptrdiff_t ldh, int n) {
  const int nb = n / 4 * 4;
  for (int b = 0; b + 4 <= nb; b += 4) {
    for (int a = b + 4; a + 4 <= nb; a += 4) {
      const double* src = H + a + b * ldh;  // rows a.., columns b..
      const __m256d c0 = _mm256_loadu_pd(src), c1 = _mm256_loadu_pd(src + ldh),
                    c2 = _mm256_loadu_pd(src + 2 * ldh), c3 = _mm256_loadu_pd(src + 3 * ldh);
      const __m256d t0 = _mm256_unpacklo_pd(c0, c1), t1 = _mm256_unpackhi_pd(c0, c1),
                    t2 = _mm256_unpacklo_pd(c2, c3), t3 = _mm256_unpackhi_pd(c2, c3);
      double* dst = H + b + a * ldh;  // rows b.., columns a..
      _mm256_storeu_pd(dst, _mm256_permute2f128_pd(t0, t2, 0x20));
      _mm256_storeu_pd(dst + ldh, _mm256_permute2f128_pd(t1, t3, 0x20));
      _mm256_storeu_pd(dst + 2 * ldh, _mm256_permute2f128_pd(t0, t2, 0x31));
      _mm256_storeu_pd(dst + 3 * ldh, _mm256_permute2f128_pd(t1, t3, 0x31));
    }
  }
  for (int j = 1; j < n; ++j) {
    const int lo = j < nb ? j / 4 * 4 : 0;
    for (int i = lo; i < j; ++i) H[i + j * ldh] = H[j + i * ldh];
  }
}
}  // namespace avx2
FT_END_AVX2_TARGET
#endif

}  // namespace

bool avx2Available() {
#if FT_AVX2_KERNELS
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
#else
  return false;
#endif
}

bool choleskyAndInverse(const double* H, std::ptrdiff_t ldh, int n, double tolerance, double* L,
                        std::ptrdiff_t ld, double* J0, std::ptrdiff_t ldj, double* J0t,
                        std::ptrdiff_t ldt, double* j0_squared_norm, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    return avx2::choleskyAndInverse(H, ldh, n, tolerance, L, ld, J0, ldj, J0t, ldt,
                                     j0_squared_norm);
  }
#endif
  (void)avx2;
  return baseline::choleskyAndInverse(H, ldh, n, tolerance, L, ld, J0, ldj, J0t, ldt,
                                       j0_squared_norm);
}

bool cholesky(const double* H, std::ptrdiff_t ldh, int n, double tolerance, double* L,
              std::ptrdiff_t ld, double* inv_diag, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) return avx2::cholesky(H, ldh, n, tolerance, L, ld, inv_diag);
#endif
  (void)avx2;
  return baseline::cholesky(H, ldh, n, tolerance, L, ld, inv_diag);
}

void inverseOfCholesky(const double* L, std::ptrdiff_t ld, int n, const double* inv_diag,
                       double* J0, std::ptrdiff_t ldj, double* J0t, std::ptrdiff_t ldt,
                       double* j0_squared_norm, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::inverseOfCholesky(L, ld, n, inv_diag, J0, ldj, J0t, ldt, j0_squared_norm);
    return;
  }
#endif
  (void)avx2;
  baseline::inverseOfCholesky(L, ld, n, inv_diag, J0, ldj, J0t, ldt, j0_squared_norm);
}

void choleskySolve(const double* L, std::ptrdiff_t ld, int n, const double* inv_diag,
                   const double* g, double* y, double* x, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::choleskySolve(L, ld, n, inv_diag, g, y, x);
    return;
  }
#endif
  (void)avx2;
  baseline::choleskySolve(L, ld, n, inv_diag, g, y, x);
}

void gatherStaircaseNormal(const double* Jt, std::ptrdiff_t ld, int rows, int rows_per_node, int nz,
                           int nu, int first_column, int nw, double* H, std::ptrdiff_t ldh,
                           bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::gatherStaircaseNormal(Jt, ld, rows, rows_per_node, nz, nu, first_column, nw, H, ldh);
    return;
  }
#endif
  (void)avx2;
  baseline::gatherStaircaseNormal(Jt, ld, rows, rows_per_node, nz, nu, first_column, nw, H, ldh);
}

int nonUnitRows6(const double* At, int* dense, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) return avx2::nonUnitRows6(At, dense);
#endif
  (void)avx2;
  return baseline::nonUnitRows6(At, dense);
}

void propagateUnitRows6(const double* At, const int* dense, int nd, const double* G, double* Gn,
                        int k, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::propagateUnitRows6(At, dense, nd, G, Gn, k);
    return;
  }
#endif
  (void)avx2;
  baseline::propagateUnitRows6(At, dense, nd, G, Gn, k);
}

void addColumns6(const double* G, int cols, const double* w, double* z, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::addColumns6(G, cols, w, z);
    return;
  }
#endif
  (void)avx2;
  baseline::addColumns6(G, cols, w, z);
}

void mirrorLower(double* H, std::ptrdiff_t ldh, int n, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::mirrorLower(H, ldh, n);
    return;
  }
#endif
  (void)avx2;
  baseline::mirrorLower(H, ldh, n);
}

void triangularTimes(const double* M, std::ptrdiff_t ld, int n, const double* v, double* out,
                     bool lower, int first, bool avx2) {
#if FT_AVX2_KERNELS
  if (avx2 && avx2Available()) {
    avx2::triangularTimes(M, ld, n, v, out, lower, first);
    return;
  }
#endif
  (void)avx2;
  baseline::triangularTimes(M, ld, n, v, out, lower, first);
}

}  // namespace ft::ocp::kernels
