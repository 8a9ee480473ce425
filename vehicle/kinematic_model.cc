#include "vehicle/kinematic_model.h"

#include <cmath>

#include "engine/avx2_target.h"
#include "engine/ocp/dispatched_kernels.h"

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

#if FT_AVX2_KERNELS
FT_BEGIN_AVX2_TARGET
namespace avx2 {

constexpr int kCols = kNz + kNu;  // a row of the sensitivities S = [dz/dz0, dz/du]
using Row = double[kCols];

// out = s + a k over a row.
inline void addScaledRow(double* out, const double* s, double a, const double* k) {
  const __m256d av = _mm256_set1_pd(a);
  for (int c = 0; c < kCols; c += 4) {
    _mm256_store_pd(out + c,
                    _mm256_add_pd(_mm256_load_pd(s + c), _mm256_mul_pd(av, _mm256_load_pd(k + c))));
  }
}

// out = a x + b y over a row.
inline void combineRows(double* out, double a, const double* x, double b, const double* y) {
  const __m256d av = _mm256_set1_pd(a), bv = _mm256_set1_pd(b);
  for (int c = 0; c < kCols; c += 4) {
    _mm256_store_pd(out + c, _mm256_add_pd(_mm256_mul_pd(av, _mm256_load_pd(x + c)),
                                           _mm256_mul_pd(bv, _mm256_load_pd(y + c))));
  }
}

// sensitivityProduct() on rows: K rows x, y, beta, delta (those of kappa and mu are zero and
// never read); S's rows kappa and mu are its unit rows.
inline void stage(double inv_l, const double* z, const ControlVec& u, const Row* S, double* zdot,
                  Row* K) {
  const double kappa = z[Ix::kappa], mu = z[Ix::mu], delta = z[Ix::delta];
  const double u1 = u(Ix::u1);
  const double cb = std::cos(z[Ix::beta]), sb = std::sin(z[Ix::beta]);
  const double t = std::tan(mu * delta);
  const double sec2 = 1.0 + t * t;
  const double v = kappa * u1;
  zdot[Ix::x] = v * cb;
  zdot[Ix::y] = v * sb;
  zdot[Ix::beta] = v * t * inv_l;
  zdot[Ix::delta] = u(Ix::u2);
  zdot[Ix::kappa] = 0.0;
  zdot[Ix::mu] = 0.0;
  constexpr int c_u1 = kNz + Ix::u1, c_u2 = kNz + Ix::u2;
  combineRows(K[Ix::x], -v * sb, S[Ix::beta], u1 * cb, S[Ix::kappa]);
  K[Ix::x][c_u1] += kappa * cb;
  combineRows(K[Ix::y], v * cb, S[Ix::beta], u1 * sb, S[Ix::kappa]);
  K[Ix::y][c_u1] += kappa * sb;
  {
    const __m256d a = _mm256_set1_pd(v * mu * sec2 * inv_l), b = _mm256_set1_pd(u1 * t * inv_l),
                  c = _mm256_set1_pd(v * delta * sec2 * inv_l);
    for (int col = 0; col < kCols; col += 4) {
      const __m256d ab = _mm256_add_pd(_mm256_mul_pd(a, _mm256_load_pd(S[Ix::delta] + col)),
                                       _mm256_mul_pd(b, _mm256_load_pd(S[Ix::kappa] + col)));
      _mm256_store_pd(K[Ix::beta] + col,
                      _mm256_add_pd(ab, _mm256_mul_pd(c, _mm256_load_pd(S[Ix::mu] + col))));
    }
  }
  K[Ix::beta][c_u1] += kappa * t * inv_l;
  for (int col = 0; col < kCols; ++col) K[Ix::delta][col] = 0.0;
  K[Ix::delta][c_u2] = 1.0;
}

void integrate(double inv_l, const AugVec& z0, const ControlVec& u, double h, int steps,
               AugVec& z_next, MatZZ& A, MatZU& B) {
  constexpr int ND = kNz - KinematicModel::kConstantStates;  // rows of S that change
  double z[kNz];
  for (int e = 0; e < kNz; ++e) z[e] = z0(e);
  alignas(32) Row S[kNz];
  for (int r = 0; r < kNz; ++r)
    for (int c = 0; c < kCols; ++c) S[r][c] = r == c ? 1.0 : 0.0;
  alignas(32) Row Ss[kNz];
  for (int r = 0; r < kNz; ++r)
    for (int c = 0; c < kCols; ++c) Ss[r][c] = S[r][c];
  alignas(32) Row K[4][kNz];
  double k[4][kNz];
  double zs[kNz];
  static constexpr double kStage[4] = {0.0, 0.5, 0.5, 1.0};
  for (int s = 0; s < steps; ++s) {
    stage(inv_l, z, u, S, k[0], K[0]);
    for (int j = 1; j < 4; ++j) {
      const double a = kStage[j] * h;
      for (int e = 0; e < kNz; ++e) zs[e] = z[e] + a * k[j - 1][e];
      for (int r = 0; r < ND; ++r) addScaledRow(Ss[r], S[r], a, K[j - 1][r]);
      stage(inv_l, zs, u, Ss, k[j], K[j]);
    }
    const double c = h / 6.0;
    for (int e = 0; e < kNz; ++e)
      z[e] = z[e] + c * (k[0][e] + 2.0 * k[1][e] + 2.0 * k[2][e] + k[3][e]);
    const __m256d cv = _mm256_set1_pd(c), two = _mm256_set1_pd(2.0);
    for (int r = 0; r < ND; ++r) {
      for (int col = 0; col < kCols; col += 4) {
        __m256d sum = _mm256_add_pd(_mm256_load_pd(K[0][r] + col),
                                    _mm256_mul_pd(two, _mm256_load_pd(K[1][r] + col)));
        sum = _mm256_add_pd(sum, _mm256_mul_pd(two, _mm256_load_pd(K[2][r] + col)));
        sum = _mm256_add_pd(sum, _mm256_load_pd(K[3][r] + col));
        _mm256_store_pd(S[r] + col,
                        _mm256_add_pd(_mm256_load_pd(S[r] + col), _mm256_mul_pd(cv, sum)));
      }
    }
  }
  for (int e = 0; e < kNz; ++e) z_next(e) = z[e];
  for (int r = 0; r < kNz; ++r) {
    for (int c = 0; c < kNz; ++c) A(r, c) = S[r][c];
    for (int c = 0; c < kNu; ++c) B(r, c) = S[r][kNz + c];
  }
}

}  // namespace avx2
FT_END_AVX2_TARGET
#endif

}  // namespace

bool KinematicModel::integrateWithSensitivityAvx2(const AugVec& z0, const ControlVec& u, double h,
                                                  int steps, AugVec& z_next, MatZZ& A,
                                                  MatZU& B) const {
#if FT_AVX2_KERNELS
  if (!ocp::kernels::avx2Available()) return false;
  avx2::integrate(1.0 / wheelbase_m_, z0, u, h, steps, z_next, A, B);
  return true;
#else
  (void)z0, (void)u, (void)h, (void)steps, (void)z_next, (void)A, (void)B;
  return false;
#endif
}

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
