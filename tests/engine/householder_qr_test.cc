#include "engine/ocp/householder_qr.h"

#include <gtest/gtest.h>

#include <Eigen/QR>

#include <cstring>

#include "engine/random.h"

namespace ft::ocp {
namespace {

// Eigen's packets are two doubles without fused multiply-adds: the portable x86-64 build, where
// the kernel promises Eigen's bits. Elsewhere it promises Eigen's result to rounding.
#if defined(EIGEN_VECTORIZE_SSE2) && !defined(EIGEN_VECTORIZE_AVX) && !defined(EIGEN_VECTORIZE_FMA)
constexpr bool kSameBits = true;
#else
constexpr bool kSameBits = false;
#endif

template <int R, int C>
struct Case {
  Eigen::Matrix<double, R, C> M;
  Eigen::Matrix<double, R, 1> r;
};

template <int R, int C>
void expectLikeEigen(const Case<R, C>& c, const char* what) {
  Eigen::HouseholderQR<Eigen::Matrix<double, R, C>> qr(c.M);
  Eigen::Matrix<double, R, 1> r_eigen = c.r;
  r_eigen.applyOnTheLeft(qr.householderQ().transpose());

  Eigen::Matrix<double, R, C> M = c.M;
  Eigen::Matrix<double, R, 1> r = c.r;
  double tau[C];
  householder::factorInPlace<R, C>(M.data(), tau);
  householder::applyTransposeInPlace<R, C>(M.data(), tau, r.data());

  if (kSameBits) {
    EXPECT_EQ(std::memcmp(M.data(), qr.matrixQR().data(), sizeof(double) * R * C), 0)
        << what << ": the factor\n"
        << M << "\nEigen\n"
        << qr.matrixQR();
    EXPECT_EQ(std::memcmp(tau, qr.hCoeffs().data(), sizeof tau), 0) << what << ": tau";
    EXPECT_EQ(std::memcmp(r.data(), r_eigen.data(), sizeof(double) * R), 0)
        << what << ": Q' r " << r.transpose() << "\nEigen " << r_eigen.transpose();
  } else {
    const double scale = std::max(1.0, c.M.norm());
    EXPECT_LT((M - qr.matrixQR()).norm(), 1e-12 * scale) << what;
    EXPECT_LT((r - r_eigen).norm(), 1e-12 * std::max(1.0, c.r.norm()) * scale) << what;
  }
}

template <int R, int C>
Case<R, C> randomCase(RandomStream& rng, double scale) {
  Case<R, C> c;
  for (int j = 0; j < C; ++j)
    for (int i = 0; i < R; ++i) c.M(i, j) = scale * rng.uniform(-1.0, 1.0);
  for (int i = 0; i < R; ++i) c.r(i) = rng.uniform(-10.0, 10.0);
  return c;
}

// The arrival cost's stack: an upper-triangular root over measurement rows over the process rows
// [-W X, W], with the measurement rows of an invalid fix zero.
Case<15, 12> arrivalCase(RandomStream& rng, bool gps_valid) {
  Case<15, 12> c;
  c.M.setZero();
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i <= j; ++i) c.M(i, j) = i == j ? rng.uniform(0.5, 40.0) : rng.uniform(-5, 5);
  for (int i = gps_valid ? 6 : 8; i < 9; ++i)
    for (int j = 0; j < 6; ++j) c.M(i, j) = 30.0 * rng.uniform(-1.0, 1.0);
  for (int i = 9; i < 15; ++i) {
    const double w = rng.uniform(1.0, 100.0);
    for (int j = 0; j < 6; ++j) c.M(i, j) = -w * rng.uniform(-1.0, 1.0) - (i - 9 == j ? w : 0.0);
    c.M(i, 6 + i - 9) = w;
  }
  for (int i = 0; i < 15; ++i) c.r(i) = rng.uniform(-50.0, 50.0);
  return c;
}

TEST(HouseholderQr, TheArrivalCostsStackGivesEigensFactorAndProduct) {
  RandomStream rng(31, "householder_qr");
  for (int n = 0; n < 400; ++n) {
    expectLikeEigen(arrivalCase(rng, n % 3 != 0), "arrival-cost stack");
    if (HasFailure()) return;
  }
}

TEST(HouseholderQr, RandomMatricesOfSeveralShapesGiveEigensFactorAndProduct) {
  RandomStream rng(32, "householder_qr_shapes");
  for (int n = 0; n < 100; ++n) {
    const double scale = n % 2 ? 1e-3 : 1e3;
    expectLikeEigen(randomCase<15, 12>(rng, scale), "15 x 12");
    expectLikeEigen(randomCase<9, 6>(rng, scale), "9 x 6");
    expectLikeEigen(randomCase<7, 7>(rng, scale), "7 x 7");
    expectLikeEigen(randomCase<4, 1>(rng, scale), "4 x 1");
    expectLikeEigen(randomCase<20, 3>(rng, scale), "20 x 3");
    expectLikeEigen(randomCase<8, 8>(rng, scale), "8 x 8");
    expectLikeEigen(randomCase<12, 8>(rng, scale), "12 x 8");
    expectLikeEigen(randomCase<9, 7>(rng, scale), "9 x 7");
    expectLikeEigen(randomCase<30, 20>(rng, scale), "30 x 20");
    if (HasFailure()) return;
  }
}

TEST(HouseholderQr, AColumnWithoutATailTakesNoReflection) {
  RandomStream rng(33, "householder_qr_zero");
  Case<15, 12> c = arrivalCase(rng, true);
  c.M.col(0).tail(14).setZero();  // column 0 is already triangular: tau 0
  c.M.col(3).setZero();           // a zero column: tau 0 from the reduction as well
  Eigen::Matrix<double, 15, 12> M = c.M;
  double tau[12];
  householder::factorInPlace<15, 12>(M.data(), tau);
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(M(0, 0), c.M(0, 0));
  expectLikeEigen(c, "zero tails");
}

TEST(HouseholderQr, TheFactorReproducesTheMatrix) {
  RandomStream rng(34, "householder_qr_product");
  const Case<15, 12> c = arrivalCase(rng, true);
  Eigen::Matrix<double, 15, 12> M = c.M;
  double tau[12];
  householder::factorInPlace<15, 12>(M.data(), tau);
  // Q R, with Q applied as the reflectors in reverse order to R's columns.
  Eigen::Matrix<double, 15, 12> QR = M.triangularView<Eigen::Upper>();
  for (int k = 11; k >= 0; --k) {
    Eigen::Matrix<double, 15, 1> v = Eigen::Matrix<double, 15, 1>::Zero();
    v(k) = 1.0;
    v.tail(14 - k) = M.col(k).tail(14 - k);
    QR -= tau[k] * v * (v.transpose() * QR);
  }
  EXPECT_LT((QR - c.M).norm(), 1e-12 * c.M.norm());
}

}  // namespace
}  // namespace ft::ocp
