#include "engine/ocp/riccati.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "engine/random.h"

#include <vector>
#include "tests/support/counting_allocator.h"

namespace ft {
namespace {

// The NMPC's sizes: six states (four of the model, κ and μ), two inputs, two position rows.
constexpr int NZ = 6, NU = 2, R = 2;
using Cond = ocp::Condensing<NZ, NU, R>;
using Riccati = ocp::RiccatiRecursion<NZ, NU, R>;

/// A random problem; with `unit_rows`, the rows of A for delta, kappa and mu are unit rows, as
/// in the tractor's model (delta integrates the steering rate, kappa and mu are constant).
void fillRandom(Cond& c, RandomStream& rng, bool unit_rows = false) {
  auto fill = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = rng.uniform(-1, 1);
  };
  const int N = c.intervals();
  for (int i = 0; i < N; ++i) {
    // One step of 0.2 s of a flow with rates of order one, as the tractor's: growth over 15 of
    // them stays moderate, so the dense route's Schur complement is an accurate reference.
    fill(c.A(i));
    c.A(i) = Eigen::Matrix<double, NZ, NZ>::Identity() + 0.2 * c.A(i);
    if (unit_rows) {
      for (int r : {3, 4, 5}) c.A(i).row(r) = Eigen::Matrix<double, NZ, NZ>::Identity().row(r);
    }
    fill(c.B(i));
    fill(c.c(i));
    fill(c.Ru(i));
    c.Ru(i) += 2.0 * Eigen::Matrix2d::Identity();  // the input weights keep Huu definite
    fill(c.q0(i));
  }
  for (int i = 0; i <= N; ++i) {
    fill(c.Rz(i));
    fill(c.r0(i));
  }
}

// The dense route gives the same step: with w = (dz_0, du) and H, g of the condensed problem,
// du = -Huu^{-1} (g_u + Huz dz_0), and the cost-to-go at node 0 is the Schur complement
// P0 = Hzz - Hzu Huu^{-1} Huz with p0 = g_z - Hzu Huu^{-1} g_u.
TEST(RiccatiRecursion, GivesTheStepAndCostToGoOfTheDenseCondensedProblem) {
  RandomStream rng(7, "riccati");
  for (const bool unit_rows : {false, true})
    for (int N : {1, 2, 7, 15}) {
      SCOPED_TRACE(unit_rows ? "unit rows" : "dense rows");
      Cond c(N);
      fillRandom(c, rng, unit_rows);
      c.condense();
      const int nu = NU * N;
      const Eigen::MatrixXd Huu = c.H().bottomRightCorner(nu, nu);
      const Eigen::MatrixXd Huz = c.H().bottomLeftCorner(nu, NZ);
      const Eigen::MatrixXd Hzz = c.H().topLeftCorner(NZ, NZ);
      const Eigen::VectorXd gu = c.g().tail(nu);
      const Eigen::VectorXd gz = c.g().head(NZ);
      Eigen::Matrix<double, NZ, 1> dz0;
      for (int l = 0; l < NZ; ++l) dz0(l) = rng.uniform(-1, 1);
      const Eigen::LLT<Eigen::MatrixXd> llt(Huu);
      ASSERT_EQ(llt.info(), Eigen::Success);
      const Eigen::VectorXd du_dense = -llt.solve(gu + Huz * dz0);
      const Eigen::MatrixXd P0_dense = Hzz - Huz.transpose() * llt.solve(Huz);
      const Eigen::VectorXd p0_dense = gz - Huz.transpose() * llt.solve(gu);

      Riccati ric(N);
      ASSERT_TRUE(ric.factorize(c)) << "N = " << N;
      Eigen::VectorXd du(nu);
      ric.solve(c, dz0, du);
      const double scale = 1.0 + du_dense.cwiseAbs().maxCoeff();
      EXPECT_LT((du - du_dense).cwiseAbs().maxCoeff(), 1e-11 * scale) << "N = " << N;
      EXPECT_LT((ric.P0() - P0_dense).cwiseAbs().maxCoeff(),
                1e-11 * (1.0 + P0_dense.cwiseAbs().maxCoeff()))
          << "N = " << N;
      EXPECT_LT((ric.p0() - p0_dense).cwiseAbs().maxCoeff(),
                1e-11 * (1.0 + p0_dense.cwiseAbs().maxCoeff()))
          << "N = " << N;
    }
}

// The NMPC's two extra terms: Huu's regularization is the condensed Hessian's diagonal term on
// the inputs, and the parametric input gradient theta t is the condensed gradient's term theta
// (t, t, ..., t); the rollout's states are dz_{i+1} = A_i dz_i + B_i du_i + c_i.
TEST(RiccatiRecursion, TheRegularizationAndTheParametricGradientAreTheDenseProblemsTerms) {
  RandomStream rng(10, "riccati");
  const int N = 15, nu = NU * N;
  Cond c(N);
  fillRandom(c, rng, true);
  c.condense();
  const double lambda = 0.3, theta = 0.7;
  const Eigen::Vector2d t(rng.uniform(-1, 1), rng.uniform(-1, 1));
  Eigen::Matrix<double, NZ, 1> dz0;
  for (int l = 0; l < NZ; ++l) dz0(l) = rng.uniform(-1, 1);
  Eigen::MatrixXd Huu = c.H().bottomRightCorner(nu, nu);
  Huu.diagonal().array() += lambda;
  Eigen::VectorXd gu = c.g().tail(nu) + c.H().bottomLeftCorner(nu, NZ) * dz0;
  for (int i = 0; i < N; ++i) gu.segment<NU>(NU * i) += theta * t;
  const Eigen::VectorXd du_dense = -Huu.llt().solve(gu);

  Riccati ric(N);
  ASSERT_TRUE(ric.factorize(c, lambda, t));
  Eigen::VectorXd du(nu);
  std::vector<Eigen::Matrix<double, NZ, 1>> dz(N + 1);
  ric.solve(c, dz0, du, theta, &dz);
  EXPECT_LT((du - du_dense).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + du_dense.cwiseAbs().maxCoeff()));
  EXPECT_EQ(dz[0], dz0);
  for (int i = 0; i < N; ++i) {
    const Eigen::Matrix<double, NZ, 1> next =
        c.A(i) * dz[i] + c.B(i) * du.segment<NU>(NU * i) + c.c(i);
    EXPECT_LT((dz[i + 1] - next).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + next.cwiseAbs().maxCoeff()))
        << "node " << i + 1;
  }
}

TEST(RiccatiRecursion, AnInputHessianThatIsNotPositiveDefiniteFailsTheFactorization) {
  RandomStream rng(8, "riccati");
  Cond c(5);
  fillRandom(c, rng);
  c.B(2).setZero();  // interval 2's inputs move nothing and cost nothing: Huu = 0
  c.Ru(2).setZero();
  Riccati ric(5);
  EXPECT_FALSE(ric.factorize(c));
  EXPECT_FALSE(ric.factorized());
  c.Ru(2) = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(ric.factorize(c));
  EXPECT_TRUE(ric.factorized());
}

TEST(RiccatiRecursion, FactorizeAndSolveDoNotAllocate) {
  RandomStream rng(9, "riccati");
  Cond c(15);
  fillRandom(c, rng, true);
  Riccati ric(15);
  Eigen::VectorXd du(NU * 15);
  const Eigen::Matrix<double, NZ, 1> dz0 = Eigen::Matrix<double, NZ, 1>::Constant(0.1);
  test::AllocationCounter count;
  const bool ok = ric.factorize(c);
  ric.solve(c, dz0, du);
  EXPECT_EQ(count.stop(), 0);
  EXPECT_TRUE(ok);
}

}  // namespace
}  // namespace ft
