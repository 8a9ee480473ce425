#include "engine/ocp/condensing.h"

#include <gtest/gtest.h>

#include "engine/ocp/dispatched_kernels.h"
#include "engine/random.h"

#include <cmath>
#include <limits>
#include <vector>

namespace ft {
namespace {

constexpr int NZ = 3, NU = 2, R = 4;
using Cond = ocp::Condensing<NZ, NU, R>;
constexpr double kTol = 1e-10;

// The affine map w -> stacked residuals (state rows of every node, then input rows of every
// interval), evaluated by plain forward recursion, without condensing.
Eigen::VectorXd residuals(const Cond& c, const Eigen::VectorXd& w) {
  const int N = c.intervals();
  Eigen::VectorXd out(R * (N + 1) + NU * N);
  Eigen::Matrix<double, NZ, 1> dz = w.head<NZ>();
  for (int i = 0; i <= N; ++i) {
    out.segment<R>(R * i) = c.r0(i) + c.Rz(i) * dz;
    if (i < N) {
      const Eigen::Matrix<double, NU, 1> du = w.segment<NU>(c.uColumn(i));
      out.segment<NU>(R * (N + 1) + NU * i) = c.q0(i) + c.Ru(i) * du;
      dz = c.A(i) * dz + c.B(i) * du + c.c(i);
    }
  }
  return out;
}

TEST(Condensing, HessianAndGradientEqualThoseOfTheUncondensedLeastSquares) {
  RandomStream rng(31, "cond");
  auto fill = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = rng.uniform(-1, 1);
  };
  for (int N : {1, 2, 7, 15}) {
    Cond c(N);
    for (int i = 0; i < N; ++i) {
      fill(c.A(i));
      fill(c.B(i));
      fill(c.c(i));
      fill(c.Ru(i));
      fill(c.q0(i));
    }
    for (int i = 0; i <= N; ++i) {
      fill(c.Rz(i));
      fill(c.r0(i));
    }
    c.condense();
    const int nw = c.nw();
    const Eigen::VectorXd r0 = residuals(c, Eigen::VectorXd::Zero(nw));
    Eigen::MatrixXd J(r0.size(), nw);
    for (int j = 0; j < nw; ++j)
      J.col(j) = residuals(c, Eigen::VectorXd::Unit(nw, j)) - r0;  // exact: the map is affine
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r0;
    EXPECT_LT((H - c.H()).cwiseAbs().maxCoeff(), kTol * (1 + H.cwiseAbs().maxCoeff())) << N;
    EXPECT_LT((g - c.g()).cwiseAbs().maxCoeff(), kTol * (1 + g.cwiseAbs().maxCoeff())) << N;
    // dz_i = G_i w + e_i, by the product and by addExpansion(), reproduces the recursion for a
    // random w.
    Eigen::VectorXd w(nw);
    for (int j = 0; j < nw; ++j) w(j) = rng.uniform(-1, 1);
    Eigen::Matrix<double, NZ, 1> dz = w.head<NZ>();
    for (int i = 0; i <= N; ++i) {
      EXPECT_LT((c.G(i) * w + c.e(i) - dz).norm(), kTol);
      Eigen::Matrix<double, NZ, 1> expanded = c.e(i);
      c.addExpansion(i, w, expanded);
      EXPECT_LT((expanded - dz).norm(), kTol);
      if (i < N) dz = c.A(i) * dz + c.B(i) * w.segment<NU>(c.uColumn(i)) + c.c(i);
    }
  }
}

TEST(Condensing, TheAvx2KernelsGatherTheBaselineKernelsBits) {
  // H = J'J is gathered on kernels four lanes wide where the CPU has AVX2, with the two-lane
  // kernels' expression for every entry: the two must agree to the last bit, with and without
  // the fixed initial state, for horizons whose rows leave every remainder of four and of two.
  if (!ocp::kernels::avx2Available()) GTEST_SKIP() << "no AVX2 kernels on this CPU or build";
  RandomStream rng(37, "cond/avx2");
  auto fill = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = rng.uniform(-1, 1);
  };
  for (int N : {1, 2, 3, 5, 8, 15, 16}) {
    Cond wide(N);
    for (int i = 0; i < N; ++i) {
      fill(wide.A(i));
      fill(wide.B(i));
      fill(wide.c(i));
      fill(wide.Ru(i));
      fill(wide.q0(i));
    }
    for (int i = 0; i <= N; ++i) {
      fill(wide.Rz(i));
      fill(wide.r0(i));
    }
    Cond baseline = wide;  // the same problem
    baseline.setAvx2Kernels(false);
    for (bool fixed : {false, true}) {
      wide.condense(fixed);
      baseline.condense(fixed);
      for (int j = 0; j < wide.nw(); ++j) {
        for (int i = 0; i < wide.nw(); ++i) {
          ASSERT_EQ(wide.H()(i, j), baseline.H()(i, j))
              << "N " << N << ", fixed " << fixed << ", H(" << i << ", " << j << ")";
        }
      }
    }
  }
}

// The structured paths: unit rows of A (integrators, constant parameters) carried over, state
// rows that read a single state or none, and the fixed initial state, whose dz_0 coupling of the
// gradient comes from addInitialStateGradient() instead of H's dz_0 columns.
TEST(Condensing, StructuredRowsAndTheFixedInitialStateGiveTheSameQp) {
  RandomStream rng(32, "cond-structured");
  auto fill = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = rng.uniform(-1, 1);
  };
  const int N = 9;
  Cond c(N), full(N);
  for (int i = 0; i < N; ++i) {
    fill(c.A(i));
    if (i % 3 != 0) c.A(i).row(NZ - 1) = Eigen::Matrix<double, 1, NZ>::Unit(NZ - 1);
    if (i % 2 == 0) c.A(i).row(1) = Eigen::Matrix<double, 1, NZ>::Unit(1);
    fill(c.B(i));
    fill(c.c(i));
    fill(c.Ru(i));
    fill(c.q0(i));
  }
  for (int i = 0; i <= N; ++i) {
    fill(c.Rz(i));
    c.Rz(i).row(0) = rng.uniform(0.5, 2) * Eigen::Matrix<double, 1, NZ>::Unit(i % NZ);
    c.Rz(i)(1, (i + 1) % NZ) = 0.0;  // a row that reads two states
    if (i % 2 == 1) c.Rz(i).row(R - 1).setZero();
    fill(c.r0(i));
  }
  for (int i = 0; i < N; ++i) {
    full.A(i) = c.A(i);
    full.B(i) = c.B(i);
    full.c(i) = c.c(i);
    full.Ru(i) = c.Ru(i);
    full.q0(i) = c.q0(i);
  }
  for (int i = 0; i <= N; ++i) {
    full.Rz(i) = c.Rz(i);
    full.r0(i) = c.r0(i);
  }
  full.condense();
  const int nw = full.nw(), nu = nw - NZ;
  const Eigen::VectorXd r0 = residuals(full, Eigen::VectorXd::Zero(nw));
  Eigen::MatrixXd J(r0.size(), nw);
  for (int j = 0; j < nw; ++j) J.col(j) = residuals(full, Eigen::VectorXd::Unit(nw, j)) - r0;
  const Eigen::MatrixXd H = J.transpose() * J;
  const double scale = 1 + H.cwiseAbs().maxCoeff();
  EXPECT_LT((H - full.H()).cwiseAbs().maxCoeff(), kTol * scale);

  c.condense(true);
  EXPECT_EQ(c.H().leftCols<NZ>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(c.H().topRows<NZ>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((H.bottomRightCorner(nu, nu) - c.H().bottomRightCorner(nu, nu)).cwiseAbs().maxCoeff(),
            kTol * scale);
  EXPECT_LT((full.g() - c.g()).cwiseAbs().maxCoeff(), kTol * (1 + full.g().cwiseAbs().maxCoeff()));
  Eigen::Matrix<double, NZ, 1> dz0;
  fill(dz0);
  Eigen::VectorXd gu = Eigen::VectorXd::Zero(nu);
  c.addInitialStateGradient(dz0, gu);
  const Eigen::VectorXd expected = H.bottomLeftCorner(nu, NZ) * dz0;
  EXPECT_LT((gu - expected).cwiseAbs().maxCoeff(), kTol * scale);
}

TEST(DenseKernels, TheNonUnitRowsAreFoundAlikeOnBothPaths) {
  // Every subset of the six rows made non-unit by one entry, on or off the diagonal, of every
  // kind that compares unequal (a value, a NaN) and the one that does not (-0 for 0): the rows
  // found are exactly the changed ones, in order, on both paths.
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (int mask = 0; mask < 64; ++mask) {
    for (int kind = 0; kind < 4; ++kind) {
      Eigen::Matrix<double, 6, 6> At = Eigen::Matrix<double, 6, 6>::Identity();
      for (int r = 0; r < 6; ++r) {
        if (!(mask >> r & 1)) continue;
        const int l = (r + kind + mask) % 6;  // the entry of row r changed
        At(l, r) = kind == 0 ? 0.5 : kind == 1 ? kNaN : kind == 2 ? -1.0 : 2.0;
      }
      for (int r = 0; r < 6; ++r) {
        if (!(mask >> r & 1)) At((r + 1) % 6, r) = -0.0;  // equal to 0: still a unit row
      }
      for (int path = 0; path < 2; ++path) {
        if (path == 1 && !ocp::kernels::avx2Available()) continue;
        int dense[6] = {-1, -1, -1, -1, -1, -1};
        const int nd = ocp::kernels::nonUnitRows6(At.data(), dense, path == 1);
        int expected = 0;
        for (int r = 0; r < 6; ++r) {
          if (!(mask >> r & 1)) continue;
          ASSERT_LT(expected, nd) << "mask " << mask << ", kind " << kind << ", path " << path;
          EXPECT_EQ(dense[expected], r) << "mask " << mask << ", kind " << kind;
          ++expected;
        }
        EXPECT_EQ(nd, expected) << "mask " << mask << ", kind " << kind << ", path " << path;
      }
    }
  }
}

TEST(DenseKernels, TheUnitRowPropagationIsTheProductAndAlikeOnBothPaths) {
  // Gn = A G for a 6-row G whose A is the identity but for the listed rows: every column count
  // (the remainders of four and of two), every number of such rows; the unit rows copied exactly,
  // the others the product to rounding, both paths bit for bit, nothing written past column k.
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  RandomStream rng(41, "kernels/propagate");
  for (int k = 1; k <= 14; ++k) {
    for (int nd = 0; nd <= 5; ++nd) {
      Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity();
      constexpr int kOrder[6] = {2, 0, 4, 1, 5, 3};
      int dense[6];
      for (int d = 0; d < nd; ++d) dense[d] = kOrder[(d + k) % 6];  // distinct rows
      for (int d = 0; d < nd; ++d)
        for (int l = 0; l < 6; ++l) A(dense[d], l) = rng.uniform(-2.0, 2.0);
      const Eigen::Matrix<double, 6, 6> At = A.transpose();
      Eigen::MatrixXd G(6, k);
      for (int c = 0; c < k; ++c)
        for (int l = 0; l < 6; ++l) G(l, c) = rng.uniform(-1.0, 1.0);
      std::vector<double> out[2] = {std::vector<double>(6 * (k + 1), kNaN),
                                    std::vector<double>(6 * (k + 1), kNaN)};
      for (int path = 0; path < 2; ++path)
        ocp::kernels::propagateUnitRows6(At.data(), dense, nd, G.data(), out[path].data(), k,
                                         path == 1);
      const Eigen::MatrixXd expected = A * G;
      for (int c = 0; c < k; ++c) {
        for (int l = 0; l < 6; ++l) {
          const double v = out[0][6 * c + l];
          bool is_dense = false;
          for (int d = 0; d < nd; ++d) is_dense = is_dense || dense[d] == l;
          if (is_dense) {
            EXPECT_NEAR(v, expected(l, c), 1e-14) << "k " << k << ", nd " << nd;
          } else {
            EXPECT_EQ(v, G(l, c)) << "k " << k << ", nd " << nd << ", a unit row";
          }
          if (ocp::kernels::avx2Available()) {
            EXPECT_EQ(out[1][6 * c + l], v)
                << "k " << k << ", nd " << nd << ", (" << l << ", " << c << ")";
          }
        }
      }
      for (int path = 0; path < 2; ++path)
        for (int l = 0; l < 6; ++l) EXPECT_TRUE(std::isnan(out[path][6 * k + l]));
    }
  }
}

TEST(DenseKernels, TheExpansionIsTheProductAndAlikeOnBothPaths) {
  // z += G w over the first cols columns of a 6-row G: against Eigen's product, the two paths
  // bit for bit, for every column count.
  RandomStream rng(47, "kernels/expansion");
  for (int cols = 0; cols <= 13; ++cols) {
    Eigen::MatrixXd G(6, cols);
    Eigen::VectorXd w(cols);
    Eigen::Matrix<double, 6, 1> z0;
    for (int c = 0; c < cols; ++c) {
      w(c) = rng.uniform(-1.0, 1.0);
      for (int r = 0; r < 6; ++r) G(r, c) = rng.uniform(-1.0, 1.0);
    }
    for (int r = 0; r < 6; ++r) z0(r) = rng.uniform(-1.0, 1.0);
    Eigen::Matrix<double, 6, 1> z[2] = {z0, z0};
    for (int path = 0; path < 2; ++path)
      ocp::kernels::addColumns6(G.data(), cols, w.data(), z[path].data(), path == 1);
    const Eigen::Matrix<double, 6, 1> expected = z0 + G * w;
    EXPECT_LT((z[0] - expected).cwiseAbs().maxCoeff(), 1e-14) << "cols " << cols;
    if (ocp::kernels::avx2Available()) {
      EXPECT_EQ(z[1], z[0]) << "cols " << cols;
    }
  }
}

TEST(DenseKernels, TheMirrorCopiesTheLowerTriangleOnBothPaths) {
  // Every size (whole blocks of four and every remainder), a leading dimension past the size:
  // the strict upper triangle becomes the lower one's transpose, bit for bit, on both paths;
  // the lower triangle, the diagonal and the rows past n stay as they were.
  RandomStream rng(43, "kernels/mirror");
  for (int n = 1; n <= 13; ++n) {
    const int ld = n + 3;
    Eigen::MatrixXd M(ld, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < ld; ++i) M(i, j) = rng.uniform(-1.0, 1.0);
    for (int path = 0; path < 2; ++path) {
      if (path == 1 && !ocp::kernels::avx2Available()) continue;
      Eigen::MatrixXd H = M;
      ocp::kernels::mirrorLower(H.data(), ld, n, path == 1);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < ld; ++i) {
          const double want = (i < j) ? M(j, i) : M(i, j);
          EXPECT_EQ(H(i, j), want)
              << "n " << n << ", path " << path << ", (" << i << ", " << j << ")";
        }
      }
    }
  }
}

}  // namespace
}  // namespace ft
