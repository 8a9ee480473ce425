#pragma once
// The paper's kinematic slip model (Kraus et al. 2013, Sec. 2, Eq. 1) and its measurement function
// (Eq. 6), on the state augmented with the slip parameters, z = (x_pos, y_pos, beta, delta, kappa,
// mu) with p' = 0, so that the shooting solvers integrate one ODE and get the parameter
// sensitivities with the state sensitivities. Frames: world x east, y north; beta is the heading
// from +x, counter-clockwise. SI units.
//
//   x' = kappa u1 cos(beta)     y' = kappa u1 sin(beta)
//   beta' = kappa u1 tan(mu delta) / l     delta' = u2     kappa' = mu' = 0
//   h(x, u) = (x - d cos(beta), y - d sin(beta), delta, u1, u2)

#include <cmath>

#include "engine/types.h"

namespace ft {

/// The steering angle beyond which the steering slip factor mu shows in the motion: only while
/// |delta| exceeds it is mu counted as observed — in the plant's truth, the MHE's turn count
/// (Sec. 6) and the metrics' mu error [rad] (10 deg).
inline constexpr double kMuMinSteerAngle_rad = 10.0 * M_PI / 180.0;

/// Jacobian types, named after what they relate (J_a_b = d a / d b).
using MatZZ = Eigen::Matrix<double, kNz, kNz>;
using MatZU = Eigen::Matrix<double, kNz, kNu>;
using Vec3 = Eigen::Matrix<double, kNyState, 1>;
using MatYZ = Eigen::Matrix<double, kNyState, kNz>;

/// The kinematic model of Eq. 1 and Eq. 6. Holds only constants; const and reentrant.
class KinematicModel {
 public:
  static constexpr int kStates = kNz;
  static constexpr int kControls = kNu;
  /// The trailing kNp states (kappa, mu) are constant: p' = 0.
  static constexpr int kConstantStates = kNp;

  /// @param wheelbase_m l, distance rear to front axle [m] (paper: 1.4 m).
  /// @param antenna_offset_m d, GPS antenna behind the rear axle [m] (paper: 0.4 m).
  explicit KinematicModel(double wheelbase_m = 1.4, double antenna_offset_m = 0.4);

  double wheelbase_m() const { return wheelbase_m_; }
  double antenna_offset_m() const { return antenna_offset_m_; }

  /// With true, the motion of Eq. 1 (f, its Jacobians and sensitivities, the RK4 intervals) takes
  /// its sines, cosines and tangents from engine/poly_trig.h's polynomials instead of the
  /// library's: within a few ulp of them, and four intervals at a time in the lanes of an AVX2
  /// register. The measurement function keeps the library's. Default false: the library's.
  void setPolynomialTrig(bool on) { polynomial_trig_ = on; }
  friend KinematicModel withPolynomialTrig(KinematicModel m, bool on) {
    m.setPolynomialTrig(on);
    return m;
  }

  /// dz/dt of Eq. 1 (zero for the parameters).
  AugVec f(const AugVec& z, const ControlVec& u) const;

  /// dz/dt and its analytic Jacobians J_f_z (6x6) and J_f_u (6x2).
  void fWithJacobians(const AugVec& z, const ControlVec& u, AugVec& zdot, MatZZ& J_f_z,
                      MatZU& J_f_u) const;

  /// dz/dt and the forward-sensitivity product K = J_f_z S + [0 J_f_u] for S = dz/d(z0, u)
  /// (6 x 8), computed from the sparsity of Eq. 1: 7 row updates instead of a dense 6x6x8 product.
  void fWithSensitivity(const AugVec& z, const ControlVec& u,
                        const Eigen::Matrix<double, kNz, kNz + kNu>& S, AugVec& zdot,
                        Eigen::Matrix<double, kNz, kNz + kNu>& K) const;
  /// The same with row-major sensitivities (what the RK4 integrator keeps): the row updates
  /// then run over contiguous rows.
  void fWithSensitivity(const AugVec& z, const ControlVec& u,
                        const Eigen::Matrix<double, kNz, kNz + kNu, Eigen::RowMajor>& S,
                        AugVec& zdot,
                        Eigen::Matrix<double, kNz, kNz + kNu, Eigen::RowMajor>& K) const;

  /// One interval of `steps` RK4 steps of length h with the sensitivities A = dF/dz and
  /// B = dF/du, on AVX2 kernels: ocp::Rk4Sensitivity's loop with fWithSensitivity, every entry
  /// by the same operations in the same order, so the same bits (AVX2 has no FMA; rows of eight
  /// sensitivities take two four-lane registers instead of four two-lane ones). Returns false,
  /// computing nothing, where the build or the CPU has no AVX2 path.
  bool integrateWithSensitivityAvx2(const AugVec& z0, const ControlVec& u, double h, int steps,
                                    AugVec& z_next, MatZZ& A, MatZU& B) const;
  /// integrateWithSensitivityAvx2 for n independent intervals (z0[i], u[i]), four at a time in
  /// the lanes of a register: the same bits, with four intervals' trigonometry in flight where
  /// one interval's stages would wait on their own. Returns false, computing nothing, where the
  /// build or the CPU has no AVX2 path.
  bool integrateIntervalsWithSensitivityAvx2(const AugVec* z0, const ControlVec* u, int n,
                                             double h, int steps, AugVec* z_next, MatZZ* A,
                                             MatZU* B) const;

  /// State-dependent part of Eq. 6: (GPS antenna x, y, steering angle).
  Vec3 hState(const AugVec& z) const;

  /// hState and its analytic Jacobian J_h_z (3x6).
  void hStateWithJacobian(const AugVec& z, Vec3& h, MatYZ& J_h_z) const;

  /// The full Eq. 6, h(x, u) = (x - d cos b, y - d sin b, delta, u1, u2).
  Eigen::Matrix<double, 5, 1> h(const AugVec& z, const ControlVec& u) const;

 private:
  double wheelbase_m_;
  double antenna_offset_m_;
  bool polynomial_trig_ = false;
};

}  // namespace ft
