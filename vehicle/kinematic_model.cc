#include "vehicle/kinematic_model.h"

#include <cmath>

namespace ft {

KinematicModel::KinematicModel(double wheelbase_m, double antenna_offset_m)
    : wheelbase_m_(wheelbase_m), antenna_offset_m_(antenna_offset_m) {}

AugVec KinematicModel::f(const AugVec& z, const ControlVec& u) const {
  const double v = z(Ix::kappa) * u(Ix::u1);
  AugVec zdot;
  zdot << v * std::cos(z(Ix::beta)), v * std::sin(z(Ix::beta)),
      v * std::tan(z(Ix::mu) * z(Ix::delta)) / wheelbase_m_, u(Ix::u2), 0.0, 0.0;
  return zdot;
}

void KinematicModel::fWithJacobians(const AugVec& z, const ControlVec& u, AugVec& zdot,
                                    MatZZ& J_f_z, MatZU& J_f_u) const {
  const double kappa = z(Ix::kappa), mu = z(Ix::mu), delta = z(Ix::delta);
  const double u1 = u(Ix::u1);
  const double cb = std::cos(z(Ix::beta)), sb = std::sin(z(Ix::beta));
  const double t = std::tan(mu * delta);
  const double sec2 = 1.0 + t * t;
  const double inv_l = 1.0 / wheelbase_m_;
  const double v = kappa * u1;

  zdot << v * cb, v * sb, v * t * inv_l, u(Ix::u2), 0.0, 0.0;

  J_f_z.setZero();
  J_f_z(Ix::x, Ix::beta) = -v * sb;
  J_f_z(Ix::x, Ix::kappa) = u1 * cb;
  J_f_z(Ix::y, Ix::beta) = v * cb;
  J_f_z(Ix::y, Ix::kappa) = u1 * sb;
  J_f_z(Ix::beta, Ix::delta) = v * mu * sec2 * inv_l;
  J_f_z(Ix::beta, Ix::kappa) = u1 * t * inv_l;
  J_f_z(Ix::beta, Ix::mu) = v * delta * sec2 * inv_l;

  J_f_u.setZero();
  J_f_u(Ix::x, Ix::u1) = kappa * cb;
  J_f_u(Ix::y, Ix::u1) = kappa * sb;
  J_f_u(Ix::beta, Ix::u1) = kappa * t * inv_l;
  J_f_u(Ix::delta, Ix::u2) = 1.0;
}

namespace {

// K = J_f_z S + [0 J_f_u] from the sparsity of Eq. 1, for either storage order of S and K.
template <class Ms>
void sensitivityProduct(double inv_l, const AugVec& z, const ControlVec& u, const Ms& S,
                        AugVec& zdot, Ms& K) {
  const double kappa = z(Ix::kappa), mu = z(Ix::mu), delta = z(Ix::delta);
  const double u1 = u(Ix::u1);
  const double cb = std::cos(z(Ix::beta)), sb = std::sin(z(Ix::beta));
  const double t = std::tan(mu * delta);
  const double sec2 = 1.0 + t * t;
  const double v = kappa * u1;
  zdot << v * cb, v * sb, v * t * inv_l, u(Ix::u2), 0.0, 0.0;
  constexpr int c_u1 = kNz + Ix::u1, c_u2 = kNz + Ix::u2;
  K.row(Ix::x) = (-v * sb) * S.row(Ix::beta) + (u1 * cb) * S.row(Ix::kappa);
  K(Ix::x, c_u1) += kappa * cb;
  K.row(Ix::y) = (v * cb) * S.row(Ix::beta) + (u1 * sb) * S.row(Ix::kappa);
  K(Ix::y, c_u1) += kappa * sb;
  K.row(Ix::beta) = (v * mu * sec2 * inv_l) * S.row(Ix::delta) +
                    (u1 * t * inv_l) * S.row(Ix::kappa) +
                    (v * delta * sec2 * inv_l) * S.row(Ix::mu);
  K(Ix::beta, c_u1) += kappa * t * inv_l;
  K.row(Ix::delta).setZero();
  K(Ix::delta, c_u2) = 1.0;
  K.row(Ix::kappa).setZero();
  K.row(Ix::mu).setZero();
}

}  // namespace

void KinematicModel::fWithSensitivity(const AugVec& z, const ControlVec& u,
                                      const Eigen::Matrix<double, kNz, kNz + kNu>& S, AugVec& zdot,
                                      Eigen::Matrix<double, kNz, kNz + kNu>& K) const {
  sensitivityProduct(1.0 / wheelbase_m_, z, u, S, zdot, K);
}

void KinematicModel::fWithSensitivity(
    const AugVec& z, const ControlVec& u,
    const Eigen::Matrix<double, kNz, kNz + kNu, Eigen::RowMajor>& S, AugVec& zdot,
    Eigen::Matrix<double, kNz, kNz + kNu, Eigen::RowMajor>& K) const {
  sensitivityProduct(1.0 / wheelbase_m_, z, u, S, zdot, K);
}

Vec3 KinematicModel::hState(const AugVec& z) const {
  return Vec3(z(Ix::x) - antenna_offset_m_ * std::cos(z(Ix::beta)),
              z(Ix::y) - antenna_offset_m_ * std::sin(z(Ix::beta)), z(Ix::delta));
}

void KinematicModel::hStateWithJacobian(const AugVec& z, Vec3& h, MatYZ& J_h_z) const {
  const double cb = std::cos(z(Ix::beta)), sb = std::sin(z(Ix::beta));
  h << z(Ix::x) - antenna_offset_m_ * cb, z(Ix::y) - antenna_offset_m_ * sb, z(Ix::delta);
  J_h_z.setZero();
  J_h_z(0, Ix::x) = 1.0;
  J_h_z(0, Ix::beta) = antenna_offset_m_ * sb;
  J_h_z(1, Ix::y) = 1.0;
  J_h_z(1, Ix::beta) = -antenna_offset_m_ * cb;
  J_h_z(2, Ix::delta) = 1.0;
}

Eigen::Matrix<double, 5, 1> KinematicModel::h(const AugVec& z, const ControlVec& u) const {
  // Not a comma initializer: a 3-vector followed by scalars makes GCC 12 at -O3 -mavx2 warn
  // -Warray-bounds about a 4-wide load it never executes (estimator/course_initializer.h).
  Eigen::Matrix<double, 5, 1> y;
  y.head<kNyState>() = hState(z);
  y(kNyState) = u(Ix::u1);
  y(kNyState + 1) = u(Ix::u2);
  return y;
}

}  // namespace ft
