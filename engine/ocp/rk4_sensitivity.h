#pragma once
// Fixed-step RK4 over one sample interval with forward sensitivities (docs/design.md, section 3).
// The sensitivities are those of the discrete map itself (internal numerical differentiation of
// the RK4 stages), so the Gauss–Newton Jacobians are exact for the discretized problem.
//
// Model concept: static constexpr int kStates, kControls; and
//   Vz f(const Vz& z, const Vu& u) const;
//   void fWithSensitivity(const Vz& z, const Vu& u, const Ms& S, Vz& zdot, Ms& K) const;
// where K = J_f_z S + [0 J_f_u], so a model can exploit the sparsity of its Jacobians; Ms is
// row-major (rows of S are what such a product combines).

#include <Eigen/Core>

#include <type_traits>

namespace ft::ocp {

/// Number of trailing states with zero derivative (constant parameters), from the model's
/// optional `static constexpr int kConstantStates`; 0 when the model does not say.
template <class Model, class = void>
struct ConstantStates {
  static constexpr int value = 0;
};
template <class Model>
struct ConstantStates<Model, std::void_t<decltype(Model::kConstantStates)>> {
  static constexpr int value = Model::kConstantStates;
};

/// Whether a model brings its own vectorized interval (integrateWithSensitivityAvx2) that gives
/// the generic loop's bits.
template <class Model, class = void>
struct HasAvx2Interval : std::false_type {};
template <class Model>
struct HasAvx2Interval<Model, std::void_t<decltype(&Model::integrateWithSensitivityAvx2)>>
    : std::true_type {};

/// Whether a model brings its own vectorized run of several intervals
/// (integrateIntervalsWithSensitivityAvx2) that gives the generic loop's bits.
template <class Model, class = void>
struct HasAvx2Intervals : std::false_type {};
template <class Model>
struct HasAvx2Intervals<
    Model, std::void_t<decltype(&Model::integrateIntervalsWithSensitivityAvx2)>>
    : std::true_type {};

/// One interval of `steps` RK4 steps of length dt_s / steps, with controls held constant.
template <class Model>
class Rk4Sensitivity {
 public:
  static constexpr int NZ = Model::kStates;
  static constexpr int NU = Model::kControls;
  using Vz = Eigen::Matrix<double, NZ, 1>;
  using Vu = Eigen::Matrix<double, NU, 1>;
  using Mzz = Eigen::Matrix<double, NZ, NZ>;
  using Mzu = Eigen::Matrix<double, NZ, NU>;
  /// Sensitivities [dz/dz0, dz/du], row-major: a model's structured product combines rows.
  using Ms = Eigen::Matrix<double, NZ, NZ + NU, Eigen::RowMajor>;

  Rk4Sensitivity(const Model& model, double dt_s, int steps)
      : model_(model), h_(dt_s / steps), steps_(steps) {}

  /// z_next = F(z, u) only.
  Vz integrate(const Vz& z0, const Vu& u) const {
    Vz z = z0;
    for (int s = 0; s < steps_; ++s) {
      const Vz k1 = model_.f(z, u);
      const Vz k2 = model_.f(z + 0.5 * h_ * k1, u);
      const Vz k3 = model_.f(z + 0.5 * h_ * k2, u);
      const Vz k4 = model_.f(z + h_ * k3, u);
      z += (h_ / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    return z;
  }

  /// z_next = F(z, u), A = dF/dz, B = dF/du. The sensitivities S = [A B] are propagated through
  /// the stages with the model's structured product K = J_f_z S + [0 J_f_u]. The rows of the
  /// model's constant states have K = 0, so their rows of S stay unit rows and are not updated
  /// (the arithmetic would leave them exactly as they are).
  void integrate(const Vz& z0, const Vu& u, Vz& z_next, Mzz& A, Mzu& B) const {
    if constexpr (HasAvx2Interval<Model>::value) {
      if (avx2_ && model_.integrateWithSensitivityAvx2(z0, u, h_, steps_, z_next, A, B)) return;
    }
    constexpr int ND = NZ - ConstantStates<Model>::value;  // rows of S that change
    Vz z = z0;
    Ms S;
    S.template leftCols<NZ>().setIdentity();
    S.template rightCols<NU>().setZero();
    Vz k[4];
    Ms K[4];
    Vz zs;
    Ms Ss = S;
    static constexpr double kStage[4] = {0.0, 0.5, 0.5, 1.0};
    for (int s = 0; s < steps_; ++s) {
      model_.fWithSensitivity(z, u, S, k[0], K[0]);
      for (int j = 1; j < 4; ++j) {
        const double a = kStage[j] * h_;
        zs = z + a * k[j - 1];
        Ss.template topRows<ND>() = S.template topRows<ND>() + a * K[j - 1].template topRows<ND>();
        model_.fWithSensitivity(zs, u, Ss, k[j], K[j]);
      }
      const double c = h_ / 6.0;
      z += c * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
      S.template topRows<ND>() +=
          c * (K[0].template topRows<ND>() + 2.0 * K[1].template topRows<ND>() +
               2.0 * K[2].template topRows<ND>() + K[3].template topRows<ND>());
    }
    z_next = z;
    A = S.template leftCols<NZ>();
    B = S.template rightCols<NU>();
  }

  /// integrate(z0[i], u[i], z_next[i], A[i], B[i]) for the n independent intervals i < n, with
  /// the same bits; on the model's AVX2 run of several intervals where it has one.
  void integrateIntervals(const Vz* z0, const Vu* u, int n, Vz* z_next, Mzz* A, Mzu* B) const {
    if constexpr (HasAvx2Intervals<Model>::value) {
      if (avx2_ &&
          model_.integrateIntervalsWithSensitivityAvx2(z0, u, n, h_, steps_, z_next, A, B))
        return;
    }
    for (int i = 0; i < n; ++i) integrate(z0[i], u[i], z_next[i], A[i], B[i]);
  }

  /// Use the model's AVX2 interval where it has one and the CPU has AVX2 (the default; the
  /// same bits), or, with false, always the generic loop.
  void setAvx2Kernels(bool on) { avx2_ = on; }

  double dt_s() const { return h_ * steps_; }
  int steps() const { return steps_; }

 private:
  Model model_;
  double h_;
  int steps_;
  bool avx2_ = true;
};

}  // namespace ft::ocp
