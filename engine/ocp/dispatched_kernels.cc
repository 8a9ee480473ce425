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
