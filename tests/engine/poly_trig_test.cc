#include "engine/poly_trig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "engine/ocp/dispatched_kernels.h"
#include "engine/random.h"

namespace ft {
namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

#if FT_AVX2_KERNELS
FT_BEGIN_AVX2_TARGET
// sinCos4 and tan4 of x[0..3].
void fourLanes(const double* x, double* s, double* c, double* t) {
  __m256d sv, cv;
  trig::sinCos4(_mm256_loadu_pd(x), sv, cv);
  _mm256_storeu_pd(s, sv);
  _mm256_storeu_pd(c, cv);
  _mm256_storeu_pd(t, trig::tan4(_mm256_loadu_pd(x)));
}
FT_END_AVX2_TARGET
#endif

// |a - b| in units in the last place of b.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double ub = std::nextafter(std::abs(b), std::numeric_limits<double>::infinity());
  return std::abs(a - b) / (ub - std::abs(b));
}

TEST(PolyTrig, SineAndCosineAreWithinTwoUlpOfTheLibrarysOverTheReducedRange) {
  // Headings of every size up to the reduction's limit: 2 ulp and 2.3e-16 absolute at most
  // (the largest arguments, whose reduction rounds k pi/2's third part; 1 ulp below 60 rad).
  RandomStream r(31, "trig/accuracy");
  for (const double range : {0.8, 7.0, 60.0, 1e3, trig::kReductionLimit}) {
    double worst_sin = 0.0, worst_cos = 0.0, worst_abs = 0.0;
    for (int i = 0; i < 200000; ++i) {
      const double x = r.uniform(-range, range);
      double s, c;
      trig::sinCos(x, s, c);
      worst_sin = std::max(worst_sin, ulps(s, std::sin(x)));
      worst_cos = std::max(worst_cos, ulps(c, std::cos(x)));
      worst_abs = std::max({worst_abs, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    }
    EXPECT_LE(worst_sin, 2.0) << "|x| up to " << range;
    EXPECT_LE(worst_cos, 2.0) << "|x| up to " << range;
    EXPECT_LE(worst_abs, 2.3e-16) << "|x| up to " << range;
  }
}

TEST(PolyTrig, TheTangentIsWithinFourUlpOfTheLibrarysOverTheSteeringAngles) {
  // tan(mu delta) of Eq. 1: |mu delta| up to 1.4 rad, past every steering bound.
  RandomStream r(32, "trig/tangent");
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double x = r.uniform(-1.4, 1.4);
    worst = std::max(worst, ulps(trig::tan(x), std::tan(x)));
  }
  EXPECT_LE(worst, 4.0);
}

TEST(PolyTrig, EveryQuadrantHasTheSignsAndTheSwapOfTheLibrarys) {
  // Around each multiple of pi/4 from -8 pi to 8 pi, where the quadrant's choice of sin r or
  // cos r and of their signs changes: the same signs as the library's and within 2 ulp (sin and
  // cos within 2.3e-16 of zero where the library's are).
  for (int m = -32; m <= 32; ++m) {
    for (const double d : {-1e-9, -1e-15, 0.0, 1e-15, 1e-9}) {
      const double x = m * M_PI / 4 + d;
      double s, c;
      trig::sinCos(x, s, c);
      EXPECT_LE(std::abs(s - std::sin(x)), 2.3e-16) << x;
      EXPECT_LE(std::abs(c - std::cos(x)), 2.3e-16) << x;
      if (std::abs(std::sin(x)) > 1e-12) {
        EXPECT_EQ(std::signbit(s), std::signbit(std::sin(x))) << x;
      }
      if (std::abs(std::cos(x)) > 1e-12) {
        EXPECT_EQ(std::signbit(c), std::signbit(std::cos(x))) << x;
      }
    }
  }
}

TEST(PolyTrig, ArgumentsBeyondTheReductionAreTheLibrarys) {
  for (const double x : {1.5e5, -3e7, 1e300}) {
    double s, c;
    trig::sinCos(x, s, c);
    EXPECT_EQ(s, std::sin(x)) << x;
    EXPECT_EQ(c, std::cos(x)) << x;
  }
  for (const double x : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    double s, c;
    trig::sinCos(x, s, c);
    EXPECT_TRUE(std::isnan(s) && std::isnan(c)) << x;
  }
}

TEST(PolyTrig, FourLanesGiveTheScalarFunctionsBits) {
  if (!ocp::kernels::avx2Available()) GTEST_SKIP() << "no AVX2 path on this CPU or build";
#if FT_AVX2_KERNELS
  RandomStream r(33, "trig/lanes");
  std::vector<double> xs;
  for (int i = 0; i < 40000; ++i) xs.push_back(r.uniform(-60, 60));
  for (int i = 0; i < 4000; ++i) xs.push_back(r.uniform(-1e6, 1e6));  // some beyond the limit
  for (int m = -16; m <= 16; ++m) xs.push_back(m * M_PI / 4);
  for (const double x : {0.0, -0.0, 1e300, -std::numeric_limits<double>::infinity(), std::nan(""),
                         trig::kReductionLimit, -trig::kReductionLimit})
    xs.push_back(x);
  while (xs.size() % 4 != 0) xs.push_back(0.5);
  for (std::size_t i = 0; i < xs.size(); i += 4) {
    double s4[4], c4[4], t4[4];
    fourLanes(&xs[i], s4, c4, t4);
    for (int l = 0; l < 4; ++l) {
      double sl, cl;
      trig::sinCos(xs[i + l], sl, cl);
      const double tl = trig::tan(xs[i + l]);
      if (std::isnan(sl)) {
        EXPECT_TRUE(std::isnan(s4[l]) && std::isnan(c4[l]) && std::isnan(t4[l]));
        continue;
      }
      EXPECT_EQ(bits(s4[l]), bits(sl)) << xs[i + l];
      EXPECT_EQ(bits(c4[l]), bits(cl)) << xs[i + l];
      EXPECT_EQ(bits(t4[l]), bits(tl)) << xs[i + l];
    }
  }
#endif
}

}  // namespace
}  // namespace ft
