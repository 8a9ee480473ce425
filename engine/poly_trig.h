#pragma once
// Sine, cosine and tangent by the project's own polynomials, one argument at a time or four in
// the lanes of an AVX2 register, every lane by the scalar function's operations in its order, so
// the two give the same bits (docs/design.md, section 3). What the prediction models use with
// NmpcOptions::polynomial_trig / MheOptions::polynomial_trig: four of the solver's intervals then
// take their trigonometry together, where the library's functions take one argument at a time.
//
// The argument is reduced by the multiple k of pi/2 nearest it, r = x - k pi/2, with pi/2 in
// three parts (Cody and Waite): the first two have 33 significant bits, so k times them is exact
// for |k| < 2^20, and the reduction is accurate to about 1e-16 for |x| up to kReductionLimit;
// beyond it (and for a non-finite x) the library's functions are taken. On |r| <= pi/4 sin r and
// cos r are their Taylor polynomials of degree 17 and 16, whose first omitted terms are below
// 1e-19 and 3e-18 there. Measured against the library: within 2 ulp over the headings and
// steering angles the solvers see (tests/engine/poly_trig_test.cc). No fused multiply-add is
// used (the portable build and AVX2 have none); a native build may fuse, and its bits are its own.

#include <cmath>

#include "engine/avx2_target.h"

namespace ft::trig {

/// |x| beyond which the reduction gives way to the library's functions [rad].
inline constexpr double kReductionLimit = 1e5;
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
inline constexpr double kHalfPi1 = 0x1.921fb544p+0;        // 33 significant bits
inline constexpr double kHalfPi2 = 0x1.0b4611a6p-34;       // the next 33
inline constexpr double kHalfPi3 = 0x1.3198a2e037073p-69;  // the rest, rounded
/// sin r = r + r z (S[0] + z (S[1] + ...)), z = r^2: S[i] = (-1)^(i+1) / (2i + 3)!.
inline constexpr double kSin[8] = {
    -1.0 / 6.0,        1.0 / 120.0,        -1.0 / 5040.0,          1.0 / 362880.0,
    -1.0 / 39916800.0, 1.0 / 6227020800.0, -1.0 / 1307674368000.0, 1.0 / 355687428096000.0};
/// cos r = 1 + z (C[0] + z (C[1] + ...)): C[i] = (-1)^(i+1) / (2i + 2)!.
inline constexpr double kCos[8] = {
    -1.0 / 2.0,       1.0 / 24.0,        -1.0 / 720.0,         1.0 / 40320.0,
    -1.0 / 3628800.0, 1.0 / 479001600.0, -1.0 / 87178291200.0, 1.0 / 20922789888000.0};

/// s = sin x, c = cos x.
inline void sinCos(double x, double& s, double& c) {
  if (!(std::abs(x) <= kReductionLimit)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  const double k = std::nearbyint(x * kTwoOverPi);
  const double r = ((x - k * kHalfPi1) - k * kHalfPi2) - k * kHalfPi3;
  const double z = r * r;
  double ps = kSin[7], pc = kCos[7];
  for (int i = 6; i >= 0; --i) {
    ps = ps * z + kSin[i];
    pc = pc * z + kCos[i];
  }
  const double sr = r + (r * z) * ps;
  const double cr = 1.0 + z * pc;
  // The quadrant q = k mod 4: (sin, cos) x = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr).
  const double h = std::floor(k * 0.5);
  const bool odd = k - 2.0 * h != 0.0;
  const bool sin_negative = h - 2.0 * std::floor(h * 0.5) != 0.0;  // q = 2, 3
  const double h1 = std::floor((k + 1.0) * 0.5);
  const bool cos_negative = h1 - 2.0 * std::floor(h1 * 0.5) != 0.0;  // q = 1, 2
  const double ss = odd ? cr : sr, cc = odd ? sr : cr;
  s = sin_negative ? -ss : ss;
  c = cos_negative ? -cc : cc;
}

/// tan x = sin x / cos x.
inline double tan(double x) {
  double s, c;
  sinCos(x, s, c);
  return s / c;
}

/// The polynomials' cos(beta), sin(beta) and tan(arg), out of line: inlined, they slow the
/// library's route through the vehicle models' one-interval kernels by a quarter.
[[gnu::noinline]] inline void polynomialMotionTrig(double beta, double arg, double& cb, double& sb,
                                                   double& t) {
  sinCos(beta, sb, cb);
  t = tan(arg);
}

/// cos(beta), sin(beta) and tan(arg) of a vehicle model's motion (Eq. 1): the C library's, or
/// with `polynomial` this file's.
inline void motionTrig(bool polynomial, double beta, double arg, double& cb, double& sb,
                       double& t) {
  if (polynomial) {
    polynomialMotionTrig(beta, arg, cb, sb, t);
    return;
  }
  cb = std::cos(beta);
  sb = std::sin(beta);
  t = std::tan(arg);
}

#if FT_AVX2_KERNELS
FT_BEGIN_AVX2_TARGET
inline __m256d floorOf(__m256d v) {
  return _mm256_round_pd(v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}

/// sinCos() in each lane. Call only where ft::ocp::kernels::avx2Available().
inline void sinCos4(__m256d x, __m256d& s, __m256d& c) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m256d beyond =
      _mm256_cmp_pd(_mm256_andnot_pd(sign, x), _mm256_set1_pd(kReductionLimit), _CMP_NLE_UQ);
  const __m256d k = _mm256_round_pd(_mm256_mul_pd(x, _mm256_set1_pd(kTwoOverPi)),
                                    _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256d r = _mm256_sub_pd(x, _mm256_mul_pd(k, _mm256_set1_pd(kHalfPi1)));
  r = _mm256_sub_pd(r, _mm256_mul_pd(k, _mm256_set1_pd(kHalfPi2)));
  r = _mm256_sub_pd(r, _mm256_mul_pd(k, _mm256_set1_pd(kHalfPi3)));
  const __m256d z = _mm256_mul_pd(r, r);
  __m256d ps = _mm256_set1_pd(kSin[7]), pc = _mm256_set1_pd(kCos[7]);
  for (int i = 6; i >= 0; --i) {
    ps = _mm256_add_pd(_mm256_mul_pd(ps, z), _mm256_set1_pd(kSin[i]));
    pc = _mm256_add_pd(_mm256_mul_pd(pc, z), _mm256_set1_pd(kCos[i]));
  }
  const __m256d sr = _mm256_add_pd(r, _mm256_mul_pd(_mm256_mul_pd(r, z), ps));
  const __m256d cr = _mm256_add_pd(_mm256_set1_pd(1.0), _mm256_mul_pd(z, pc));
  const __m256d half = _mm256_set1_pd(0.5), two = _mm256_set1_pd(2.0);
  const __m256d zero = _mm256_setzero_pd();
  const __m256d h = floorOf(_mm256_mul_pd(k, half));
  const __m256d odd = _mm256_cmp_pd(_mm256_sub_pd(k, _mm256_mul_pd(two, h)), zero, _CMP_NEQ_OQ);
  const __m256d sin_negative = _mm256_cmp_pd(
      _mm256_sub_pd(h, _mm256_mul_pd(two, floorOf(_mm256_mul_pd(h, half)))), zero, _CMP_NEQ_OQ);
  const __m256d h1 = floorOf(_mm256_mul_pd(_mm256_add_pd(k, _mm256_set1_pd(1.0)), half));
  const __m256d cos_negative = _mm256_cmp_pd(
      _mm256_sub_pd(h1, _mm256_mul_pd(two, floorOf(_mm256_mul_pd(h1, half)))), zero, _CMP_NEQ_OQ);
  const __m256d ss = _mm256_blendv_pd(sr, cr, odd), cc = _mm256_blendv_pd(cr, sr, odd);
  s = _mm256_xor_pd(ss, _mm256_and_pd(sin_negative, sign));
  c = _mm256_xor_pd(cc, _mm256_and_pd(cos_negative, sign));
  if (_mm256_movemask_pd(beyond) != 0) {  // the library's, lane by lane, as sinCos() takes it
    alignas(32) double xl[4], sl[4], cl[4];
    _mm256_store_pd(xl, x);
    _mm256_store_pd(sl, s);
    _mm256_store_pd(cl, c);
    for (int l = 0; l < 4; ++l) sinCos(xl[l], sl[l], cl[l]);
    s = _mm256_load_pd(sl);
    c = _mm256_load_pd(cl);
  }
}

/// tan() in each lane.
inline __m256d tan4(__m256d x) {
  __m256d s, c;
  sinCos4(x, s, c);
  return _mm256_div_pd(s, c);
}
FT_END_AVX2_TARGET
#endif

}  // namespace ft::trig
