#pragma once
// Arrival-cost update of the MHE (Kraus et al. 2013, Sec. 3.1; docs/design.md, section 4): a
// smoothed EKF update (Robertson & Lee 1996) in the square-root form of Kühl et al. (2011), applied
// after each MHE step when the window moves on by one node.
//
// With the prior |P_L (z_0 - zbar)|^2 on the old first node (Q = P_L' P_L), the linearization at
// the solved first node, z_1 ~ X_z z_0 + c and h_s ~ H_z z_0 + e, the roots V_L, W_L of the inverse
// measurement and process covariances, the update minimises over (z_0, z_1)
//
//   |P_L (z_0 - zbar)|^2 + |V_L (y_0 - e - H_z z_0)|^2 + |W_L (z_1 - c - X_z z_0)|^2
//
// i.e. the residual M (z_0, z_1) + r with
//
//   M = [  P_L        0   ]     r = [ -P_L zbar      ]
//       [ -V_L H_z    0   ]         [  V_L (y_0 - e) ]
//       [ -W_L X_z   W_L  ]         [ -W_L c         ]
//
// M = Q_M R (Householder, in place: engine/ocp/householder_qr.h), rho = Q_M' r; the new root is
// R's diagonal block in the z_1 columns (rows NZ .. 2 NZ - 1) and the new prior
// zbar_1 = -P_{L+1}^{-1} rho(NZ .. 2 NZ - 1). On a linear model this is the Kalman filter's
// predicted mean and (inverse) covariance. The rows of the new root are signed so that its diagonal
// is non-negative (the factor is then unique). Generic in the sizes so that it can be checked on a
// linear model; fixed-size storage, no allocation in update().

#include <Eigen/Core>

#include "engine/ocp/householder_qr.h"
#include "engine/types.h"

namespace ft {

template <int NZ, int NY>
class ArrivalCostUpdate {
 public:
  using VecZ = Eigen::Matrix<double, NZ, 1>;
  using VecY = Eigen::Matrix<double, NY, 1>;
  using MatZZ = Eigen::Matrix<double, NZ, NZ>;
  using MatYZ = Eigen::Matrix<double, NY, NZ>;
  using MatYY = Eigen::Matrix<double, NY, NY>;
  static constexpr int kRows = 2 * NZ + NY;
  static constexpr int kCols = 2 * NZ;
  using StackMat = Eigen::Matrix<double, kRows, kCols>;
  using StackVec = Eigen::Matrix<double, kRows, 1>;

  /// One update in place.
  /// @param P_L    upper-triangular root of the prior weight Q = P_L' P_L; replaced by P_{L+1}.
  /// @param zbar   prior mean at the old first node; replaced by the prior at the new first node.
  /// @param X_z, c linearized transition z_1 ~ X_z z_0 + c at the solved first node.
  /// @param H_z, e linearized measurement h_s ~ H_z z_0 + e at the same point.
  /// @param y0     measurement of the old first node (rows with a zero row in V_L are ignored).
  /// @param V_L    root of the inverse measurement covariance (a zero row: no information).
  /// @param W_L    root of the inverse process covariance, W_L' W_L = W_update^{-1}.
  void update(MatZZ& P_L, VecZ& zbar, const MatZZ& X_z, const VecZ& c, const MatYZ& H_z,
              const VecY& e, const VecY& y0, const MatYY& V_L, const MatZZ& W_L) {
    M_.setZero();
    M_.template block<NZ, NZ>(0, 0) = P_L;
    M_.template block<NY, NZ>(NZ, 0).noalias() = -V_L * H_z;
    M_.template block<NZ, NZ>(NZ + NY, 0).noalias() = -W_L * X_z;
    M_.template block<NZ, NZ>(NZ + NY, NZ) = W_L;
    r_.template segment<NZ>(0).noalias() = -P_L * zbar;
    r_.template segment<NY>(NZ).noalias() = V_L * (y0 - e);
    r_.template segment<NZ>(NZ + NY).noalias() = -W_L * c;

    ocp::householder::factorInPlace<kRows, kCols>(M_.data(), tau_);
    ocp::householder::applyTransposeInPlace<kRows, kCols>(M_.data(), tau_, r_.data());

    P_L = M_.template block<NZ, NZ>(NZ, NZ).template triangularView<Eigen::Upper>();
    VecZ rho = r_.template segment<NZ>(NZ);
    for (int i = 0; i < NZ; ++i) {
      if (P_L(i, i) < 0.0) {
        P_L.row(i) = -P_L.row(i);
        rho(i) = -rho(i);
      }
    }
    zbar = -P_L.template triangularView<Eigen::Upper>().solve(rho);
  }

 private:
  StackMat M_;  // the stack, then its factor in place
  StackVec r_;
  double tau_[kCols];  // the reflectors' coefficients
};

/// The MHE's instance: z = (x, y, beta, delta, kappa, mu), h_s = (gps x, gps y, delta).
using MheArrivalCost = ArrivalCostUpdate<kNz, kNyState>;
extern template class ArrivalCostUpdate<kNz, kNyState>;

}  // namespace ft
