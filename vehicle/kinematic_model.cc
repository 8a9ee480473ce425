#include "vehicle/kinematic_model.h"

#include <algorithm>
#include <cmath>

#include "engine/avx2_target.h"
#include "engine/ocp/dispatched_kernels.h"
#include "engine/poly_trig.h"

namespace ft {

KinematicModel::KinematicModel(double wheelbase_m, double antenna_offset_m)
    : wheelbase_m_(wheelbase_m), antenna_offset_m_(antenna_offset_m) {}

AugVec KinematicModel::f(const AugVec& z, const ControlVec& u) const {
  const double v = z(Ix::kappa) * u(Ix::u1);
  double cb, sb, t;
  trig::motionTrig(polynomial_trig_, z(Ix::beta), z(Ix::mu) * z(Ix::delta), cb, sb, t);
  AugVec zdot;
  zdot << v * cb, v * sb, v * t / wheelbase_m_, u(Ix::u2), 0.0, 0.0;
  return zdot;
}

void KinematicModel::fWithJacobians(const AugVec& z, const ControlVec& u, AugVec& zdot,
                                    MatZZ& J_f_z, MatZU& J_f_u) const {
  const double kappa = z(Ix::kappa), mu = z(Ix::mu), delta = z(Ix::delta);
  const double u1 = u(Ix::u1);
  double cb, sb, t;
  trig::motionTrig(polynomial_trig_, z(Ix::beta), mu * delta, cb, sb, t);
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
void sensitivityProduct(bool polynomial, double inv_l, const AugVec& z, const ControlVec& u,
                        const Ms& S, AugVec& zdot, Ms& K) {
  const double kappa = z(Ix::kappa), mu = z(Ix::mu), delta = z(Ix::delta);
  const double u1 = u(Ix::u1);
  double cb, sb, t;
  trig::motionTrig(polynomial, z(Ix::beta), mu * delta, cb, sb, t);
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
template <bool kPolynomial>
inline void stage(double inv_l, const double* z, const ControlVec& u,
                  const Row* S, double* zdot, Row* K) {
  const double kappa = z[Ix::kappa], mu = z[Ix::mu], delta = z[Ix::delta];
  const double u1 = u(Ix::u1);
  double cb, sb, t;
  trig::motionTrig(kPolynomial, z[Ix::beta], mu * delta, cb, sb, t);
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

template <bool kPolynomial>
void integrate(double inv_l, const AugVec& z0, const ControlVec& u, double h,
               int steps, AugVec& z_next, MatZZ& A, MatZU& B) {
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
    stage<kPolynomial>(inv_l, z, u, S, k[0], K[0]);
    for (int j = 1; j < 4; ++j) {
      const double a = kStage[j] * h;
      for (int e = 0; e < kNz; ++e) zs[e] = z[e] + a * k[j - 1][e];
      for (int r = 0; r < ND; ++r) addScaledRow(Ss[r], S[r], a, K[j - 1][r]);
      stage<kPolynomial>(inv_l, zs, u, Ss, k[j], K[j]);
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


// Four intervals at once, one in each lane of a register: integrate()'s operations on every
// entry in its order, so the same bits, with the four intervals' sines, cosines and tangents
// taken by the same library calls, which the CPU overlaps where one interval's stages wait on
// its own.
namespace lanes {

using V = __m256d;
constexpr int kCols = kNz + kNu;
// The columns of S that change: z0's x and y do not enter Eq. 1, so S's columns x and y keep
// their unit columns (every product that would update them is a zero, which leaves a finite
// entry's bits as they are) and are not computed.
constexpr int kFirstCol = Ix::beta;

struct Block {  // one matrix of sensitivities, [row][column] a register of four intervals
  V e[kNz][kCols];
};

inline V mul(V a, V b) { return _mm256_mul_pd(a, b); }
inline V add(V a, V b) { return _mm256_add_pd(a, b); }
inline V neg(V a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }

// cos(beta) and sin(beta) of four lanes: the library's lane by lane, or the polynomials'.
template <bool kPolynomial>
inline void sinCos(V beta, V& sb, V& cb) {
  if constexpr (kPolynomial) {
    trig::sinCos4(beta, sb, cb);
  } else {
    alignas(32) double b[4], c[4], s[4];
    _mm256_store_pd(b, beta);
    for (int l = 0; l < 4; ++l) {
      c[l] = std::cos(b[l]);
      s[l] = std::sin(b[l]);
    }
    cb = _mm256_load_pd(c);
    sb = _mm256_load_pd(s);
  }
}

// tan(arg) of four lanes, likewise.
template <bool kPolynomial>
inline V tan(V arg) {
  if constexpr (kPolynomial) {
    return trig::tan4(arg);
  } else {
    alignas(32) double a[4], t[4];
    _mm256_store_pd(a, arg);
    for (int l = 0; l < 4; ++l) t[l] = std::tan(a[l]);
    return _mm256_load_pd(t);
  }
}

// stage() on four lanes, with t = tan(mu delta) given: the second and third stages of a step
// have the same delta (delta' = u2 is constant), so they share it.
template <bool kPolynomial>
inline void stage(V inv_l, const V* z, const V* u, V t, const Block& S, V* zdot, Block& K) {
  const V kappa = z[Ix::kappa], mu = z[Ix::mu], delta = z[Ix::delta];
  const V u1 = u[Ix::u1];
  V cb, sb;
  sinCos<kPolynomial>(z[Ix::beta], sb, cb);
  const V sec2 = add(_mm256_set1_pd(1.0), mul(t, t));
  const V v = mul(kappa, u1);
  const V zero = _mm256_setzero_pd();
  zdot[Ix::x] = mul(v, cb);
  zdot[Ix::y] = mul(v, sb);
  zdot[Ix::beta] = mul(mul(v, t), inv_l);
  zdot[Ix::delta] = u[Ix::u2];
  zdot[Ix::kappa] = zero;
  zdot[Ix::mu] = zero;
  constexpr int c_u1 = kNz + Ix::u1, c_u2 = kNz + Ix::u2;
  const V ax = mul(neg(v), sb), bx = mul(u1, cb);
  const V ay = mul(v, cb), by = mul(u1, sb);
  const V ab = mul(mul(mul(v, mu), sec2), inv_l), bb = mul(mul(u1, t), inv_l),
          cbeta = mul(mul(mul(v, delta), sec2), inv_l);
  for (int c = kFirstCol; c < kCols; ++c) {
    K.e[Ix::x][c] = add(mul(ax, S.e[Ix::beta][c]), mul(bx, S.e[Ix::kappa][c]));
    K.e[Ix::y][c] = add(mul(ay, S.e[Ix::beta][c]), mul(by, S.e[Ix::kappa][c]));
    K.e[Ix::beta][c] = add(add(mul(ab, S.e[Ix::delta][c]), mul(bb, S.e[Ix::kappa][c])),
                           mul(cbeta, S.e[Ix::mu][c]));
    K.e[Ix::delta][c] = zero;
  }
  K.e[Ix::x][c_u1] = add(K.e[Ix::x][c_u1], mul(kappa, cb));
  K.e[Ix::y][c_u1] = add(K.e[Ix::y][c_u1], mul(kappa, sb));
  K.e[Ix::beta][c_u1] = add(K.e[Ix::beta][c_u1], mul(mul(kappa, t), inv_l));
  K.e[Ix::delta][c_u2] = _mm256_set1_pd(1.0);
}

// Intervals 0..count-1 of z0, u0 (count 1 to 4; the unused lanes repeat the last interval).
template <bool kPolynomial>
void integrate(double inv_l_s, const AugVec* z0, const ControlVec* u0, int count, double h_s,
               int steps, AugVec* z_next, MatZZ* A, MatZU* B) {
  constexpr int ND = kNz - KinematicModel::kConstantStates;
  const V inv_l = _mm256_set1_pd(inv_l_s);
  V z[kNz], u[kNu];
  alignas(32) double lane[4];
  for (int e = 0; e < kNz; ++e) {
    for (int l = 0; l < 4; ++l) lane[l] = z0[std::min(l, count - 1)](e);
    z[e] = _mm256_load_pd(lane);
  }
  for (int e = 0; e < kNu; ++e) {
    for (int l = 0; l < 4; ++l) lane[l] = u0[std::min(l, count - 1)](e);
    u[e] = _mm256_load_pd(lane);
  }
  Block S, Ss, K[4];
  for (int r = 0; r < kNz; ++r)
    for (int c = 0; c < kCols; ++c) S.e[r][c] = _mm256_set1_pd(r == c ? 1.0 : 0.0);
  Ss = S;
  V k[4][kNz], zs[kNz];
  static constexpr double kStage[4] = {0.0, 0.5, 0.5, 1.0};
  const V two = _mm256_set1_pd(2.0);
  for (int s = 0; s < steps; ++s) {
    stage<kPolynomial>(inv_l, z, u, tan<kPolynomial>(mul(z[Ix::mu], z[Ix::delta])), S, k[0],
                       K[0]);
    V t_mid = _mm256_setzero_pd();
    for (int j = 1; j < 4; ++j) {
      const V a = _mm256_set1_pd(kStage[j] * h_s);
      for (int e = 0; e < kNz; ++e) zs[e] = add(z[e], mul(a, k[j - 1][e]));
      for (int r = 0; r < ND; ++r)
        for (int c = kFirstCol; c < kCols; ++c)
          Ss.e[r][c] = add(S.e[r][c], mul(a, K[j - 1].e[r][c]));
      if (j != 2) t_mid = tan<kPolynomial>(mul(zs[Ix::mu], zs[Ix::delta]));
      stage<kPolynomial>(inv_l, zs, u, t_mid, Ss, k[j], K[j]);
    }
    const V c6 = _mm256_set1_pd(h_s / 6.0);
    for (int e = 0; e < kNz; ++e) {
      const V sum = add(add(add(k[0][e], mul(two, k[1][e])), mul(two, k[2][e])), k[3][e]);
      z[e] = add(z[e], mul(c6, sum));
    }
    for (int r = 0; r < ND; ++r) {
      for (int c = kFirstCol; c < kCols; ++c) {
        const V sum = add(add(add(K[0].e[r][c], mul(two, K[1].e[r][c])), mul(two, K[2].e[r][c])),
                          K[3].e[r][c]);
        S.e[r][c] = add(S.e[r][c], mul(c6, sum));
      }
    }
  }
  for (int e = 0; e < kNz; ++e) {
    _mm256_store_pd(lane, z[e]);
    for (int l = 0; l < count; ++l) z_next[l](e) = lane[l];
  }
  for (int r = 0; r < kNz; ++r) {
    for (int c = 0; c < kCols; ++c) {
      _mm256_store_pd(lane, S.e[r][c]);
      for (int l = 0; l < count; ++l) {
        if (c < kNz)
          A[l](r, c) = lane[l];
        else
          B[l](r, c - kNz) = lane[l];
      }
    }
  }
}

}  // namespace lanes
}  // namespace avx2
FT_END_AVX2_TARGET
#endif

}  // namespace

bool KinematicModel::integrateIntervalsWithSensitivityAvx2(const AugVec* z0, const ControlVec* u,
                                                           int n, double h, int steps,
                                                           AugVec* z_next, MatZZ* A,
                                                           MatZU* B) const {
#if FT_AVX2_KERNELS
  if (!ocp::kernels::avx2Available()) return false;
  for (int i = 0; i < n; i += 4) {
    const int count = std::min(4, n - i);
    if (polynomial_trig_) {
      avx2::lanes::integrate<true>(1.0 / wheelbase_m_, z0 + i, u + i, count, h, steps,
                                   z_next + i, A + i, B + i);
    } else {
      avx2::lanes::integrate<false>(1.0 / wheelbase_m_, z0 + i, u + i, count, h, steps,
                                    z_next + i, A + i, B + i);
    }
  }
  return true;
#else
  (void)z0, (void)u, (void)n, (void)h, (void)steps, (void)z_next, (void)A, (void)B;
  return false;
#endif
}

bool KinematicModel::integrateWithSensitivityAvx2(const AugVec& z0, const ControlVec& u, double h,
                                                  int steps, AugVec& z_next, MatZZ& A,
                                                  MatZU& B) const {
#if FT_AVX2_KERNELS
  if (!ocp::kernels::avx2Available()) return false;
  if (polynomial_trig_)
    avx2::integrate<true>(1.0 / wheelbase_m_, z0, u, h, steps, z_next, A, B);
  else
    avx2::integrate<false>(1.0 / wheelbase_m_, z0, u, h, steps, z_next, A, B);
  return true;
#else
  (void)z0, (void)u, (void)h, (void)steps, (void)z_next, (void)A, (void)B;
  return false;
#endif
}

void KinematicModel::fWithSensitivity(const AugVec& z, const ControlVec& u,
                                      const Eigen::Matrix<double, kNz, kNz + kNu>& S, AugVec& zdot,
                                      Eigen::Matrix<double, kNz, kNz + kNu>& K) const {
  sensitivityProduct(polynomial_trig_, 1.0 / wheelbase_m_, z, u, S, zdot, K);
}

void KinematicModel::fWithSensitivity(
    const AugVec& z, const ControlVec& u,
    const Eigen::Matrix<double, kNz, kNz + kNu, Eigen::RowMajor>& S, AugVec& zdot,
    Eigen::Matrix<double, kNz, kNz + kNu, Eigen::RowMajor>& K) const {
  sensitivityProduct(polynomial_trig_, 1.0 / wheelbase_m_, z, u, S, zdot, K);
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
