#pragma once
// The Gauss–Newton least-squares problem of condensing.h, solved without condensing: a backward
// Riccati recursion over the intervals, then a forward rollout from the initial state's step.
// It is the sparse route to the NMPC's unconstrained step (NmpcOptions::riccati_step, with the
// dense QP where a constraint is active; docs/design.md, section 6), measured against the dense
// route (condense, then H = L L' and J0 = L^{-T}) in tests/controller/nmpc_bench.cc.
//
// With the data of a Condensing object (A_i, B_i, c_i, the state rows Rz_i, r0_i and the input
// rows Ru_i, q0_i) and dz_0 fixed, the problem is
//   min 1/2 sum_i (|r0_i + Rz_i dz_i|^2 + |q0_i + Ru_i du_i|^2)
//   s.t. dz_{i+1} = A_i dz_i + B_i du_i + c_i,
// whose cost-to-go from node i is 1/2 dz' P_i dz + p_i' dz + const. The backward pass
// (factorize(), the preparation: it needs no dz_0) takes P_N = Rz_N' Rz_N, p_N = Rz_N' r0_N and,
// for i = N-1 .. 0, with s = P_{i+1} c_i + p_{i+1},
//   Huu = Ru' Ru + B' P B,  Hux = B' P A,  hu = Ru' q0 + B' s,
//   K_i = -Huu^{-1} Hux,  k_i = -Huu^{-1} hu,
//   P_i = Rz' Rz + A' P A + Hux' K_i,  p_i = Rz' r0 + A' s + Hux' k_i;
// the forward pass (solve(), the feedback) is du_i = K_i dz_i + k_i, dz_{i+1} = A dz_i + B du_i +
// c_i. Its work is linear in N, where the dense route's is quadratic (condensing) and cubic (the
// factorization) in N. All storage is fixed-size or allocated in the constructor.
//
// Two terms of the NMPC's QP that the least squares do not hold: a regularization lambda added to
// every input's curvature (Huu += lambda I, the condensed Hessian's Levenberg–Marquardt term on
// the inputs), and an input gradient that moves with a parameter theta known only in the
// feedback, hu_i += theta t (the speed reference's change since the preparation). The backward
// pass carries the offsets' derivative kt_i = d k_i / d theta through the same gains, so the
// forward pass takes du_i = K_i dz_i + k_i + theta kt_i.

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <vector>

#include "engine/ocp/condensing.h"

namespace ft::ocp {

template <int NZ, int NU, int MaxRows>
class RiccatiRecursion {
 public:
  using Problem = Condensing<NZ, NU, MaxRows>;
  using Mzz = Eigen::Matrix<double, NZ, NZ>;
  using Muz = Eigen::Matrix<double, NU, NZ>;
  using Muu = Eigen::Matrix<double, NU, NU>;
  using Vz = Eigen::Matrix<double, NZ, 1>;
  using Vu = Eigen::Matrix<double, NU, 1>;

  explicit RiccatiRecursion(int intervals)
      : N_(intervals),
        K_(intervals, Muz::Zero()),
        k_(intervals, Vu::Zero()),
        kt_(intervals, Vu::Zero()) {}

  int intervals() const { return N_; }

  /// The backward pass over the linearization held by `p` (whose condense() need not have run).
  /// Returns false where an interval's input Hessian Huu is not positive definite, with the
  /// gains from that interval on not set.
  /// `regularization`: lambda, added to every Huu's diagonal; `parameter_gradient`: t, the
  /// input gradient's derivative in theta (see the file comment), the same for every interval.
  bool factorize(const Problem& p, double regularization = 0.0,
                 const Vu& parameter_gradient = Vu::Zero()) {
    factorized_ = false;
    Mzz P = p.Rz(N_).transpose() * p.Rz(N_);
    Vz v = p.Rz(N_).transpose() * p.r0(N_);
    Vz vt = Vz::Zero();  // d p_i / d theta
    for (int i = N_ - 1; i >= 0; --i) {
      const Mzz& A = p.A(i);
      // Plain fixed-size products: at these sizes they run near the two-lane arithmetic's peak,
      // and blocks that skip A's unit rows (delta, kappa, mu) did not run faster.
      const Mzz PA = P * A;
      const Eigen::Matrix<double, NZ, NU> PB = P * p.B(i);
      const Vz s = P * p.c(i) + v;
      Muu Huu = p.Ru(i).transpose() * p.Ru(i) + p.B(i).transpose() * PB;
      Huu.diagonal().array() += regularization;
      const Muz Hux = PB.transpose() * A;
      const Vu hu = p.Ru(i).transpose() * p.q0(i) + p.B(i).transpose() * s;
      Muu Huu_inv;
      if (!inverseOfPositiveDefinite(Huu, Huu_inv)) return false;
      K_[i].noalias() = -Huu_inv * Hux;
      k_[i].noalias() = -Huu_inv * hu;
      const Vu hut = parameter_gradient + p.B(i).transpose() * vt;
      kt_[i].noalias() = -Huu_inv * hut;
      P.noalias() = A.transpose() * PA;
      P.noalias() += p.Rz(i).transpose() * p.Rz(i);
      P.noalias() += Hux.transpose() * K_[i];
      P = 0.5 * (P + P.transpose()).eval();  // keep the cost-to-go symmetric under rounding
      v = p.Rz(i).transpose() * p.r0(i) + p.A(i).transpose() * s + Hux.transpose() * k_[i];
      vt = p.A(i).transpose() * vt + Hux.transpose() * kt_[i];
    }
    P0_ = P;
    p0_ = v;
    factorized_ = true;
    return true;
  }

  /// The forward pass from the initial state's step dz0 at parameter theta: writes du_i
  /// (i = 0..N-1) to du.segment<NU>(NU i) and, with `dz`, the states' steps dz_0..dz_N to dz
  /// (N + 1 entries). Needs a successful factorize() on the same linearization.
  template <class Out>
  void solve(const Problem& p, const Vz& dz0, Out&& du, double theta = 0.0,
             std::vector<Vz>* dz = nullptr) const {
    Vz d = dz0;
    if (dz != nullptr) (*dz)[0] = d;
    for (int i = 0; i < N_; ++i) {
      Vu u = K_[i] * d + k_[i];
      u += theta * kt_[i];
      du.template segment<NU>(NU * i) = u;
      d = p.A(i) * d + p.B(i) * u + p.c(i);
      if (dz != nullptr) (*dz)[i + 1] = d;
    }
  }

  /// The inverse of the symmetric NU x NU M where M is positive definite (relative to its
  /// diagonal, as a Cholesky factorization would accept it); false where it is not. For two
  /// inputs, the closed form: a general factorization's triangular solves cost more than its
  /// arithmetic at this size.
  static bool inverseOfPositiveDefinite(const Muu& M, Muu& inv) {
    if constexpr (NU == 2) {
      const double a = M(0, 0), b = M(1, 0), d = M(1, 1);
      const double det = a * d - b * b;
      if (!(a > 0.0) || !(d > 0.0) || !(det > 1e-14 * a * d)) return false;
      inv << d / det, -b / det, -b / det, a / det;
      return true;
    } else {
      const Eigen::LLT<Muu> llt(M);
      if (llt.info() != Eigen::Success) return false;
      inv = llt.solve(Muu::Identity());
      return true;
    }
  }

  bool factorized() const { return factorized_; }
  /// Feedback gain and offset of interval i: du_i = K(i) dz_i + k(i).
  const Muz& K(int i) const { return K_[i]; }
  const Vu& k(int i) const { return k_[i]; }
  /// The cost-to-go's Hessian and gradient at node 0 (dz_0's curvature of the whole problem).
  const Mzz& P0() const { return P0_; }
  const Vz& p0() const { return p0_; }

 private:
  int N_;
  std::vector<Muz> K_;
  std::vector<Vu> k_;
  std::vector<Vu> kt_;
  Mzz P0_ = Mzz::Zero();
  Vz p0_ = Vz::Zero();
  bool factorized_ = false;
};

}  // namespace ft::ocp
