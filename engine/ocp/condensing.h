#pragma once
// Condensing of a multiple-shooting Gauss–Newton least-squares problem (docs/design.md, section 6).
//
// Intervals i = 0..N-1 with linearized dynamics dz_{i+1} = A_i dz_i + B_i du_i + c_i, where c_i is
// the shooting gap F(zbar_i, ubar_i) - zbar_{i+1}. The condensed variables are
// w = (dz_0, du_0, ..., du_{N-1}) of size nw = NZ + NU N, and dz_i = G_i w + e_i with
// G_0 = [I 0], e_0 = 0, G_{i+1} = A_i G_i + B_i S_i, e_{i+1} = A_i e_i + c_i (S_i picks du_i).
//
// Each node has two kinds of residual rows, linearized at the guess:
//   state rows  r_i = r0_i + Rz_i dz_i            (at most MaxRows; e.g. GPS and steering angle,
//                                                   or the NMPC's position errors)
//   input rows  q_i = q0_i + Ru_i du_i            (NU rows, i < N; e.g. the measured inputs, or
//                                                   the NMPC's control penalties)
// so that the Gauss–Newton cost 1/2 sum (|r_i|^2 + |q_i|^2) is 1/2 w' H w + g' w + const with
// J_i = Rz_i G_i,  H = sum J_i' J_i + sum S_i' Ru_i' Ru_i S_i,
// g = sum J_i' (r0_i + Rz_i e_i) + sum S_i' Ru_i' q0_i.
// Keeping the input rows apart makes them cost a 2x2 block instead of a full rank update. G_i has
// nonzero columns only for dz_0 and du_0..du_{i-1}, so the stacked state rows J = [J_0; ...; J_N]
// form a staircase; the loops use that: G_{i+1} column by column (rows of A_i that are unit rows
// copied), J stored transposed, H's lower triangle gathered column by column over the nodes whose
// rows reach it, then mirrored (or left for the caller to mirror as it copies H). A controller that
// embeds dz_0 (fixes it in the feedback phase) needs H only for the inputs: condense(true) leaves
// H's dz_0 rows and columns zero, saving about 40% of the rank update, and
// addInitialStateGradient() applies the dz_0 coupling in the feedback as J_u' (J_z dz_0), a few
// hundred flops. All storage is allocated in the constructor; condense() does not allocate.

#include <Eigen/Core>

#include "engine/ocp/dense_kernels.h"
#include "engine/ocp/dispatched_kernels.h"

#include <cstddef>
#include <vector>

namespace ft::ocp {

template <int NZ, int NU, int MaxRows>
class Condensing {
 public:
  using Mzz = Eigen::Matrix<double, NZ, NZ>;
  using Mzu = Eigen::Matrix<double, NZ, NU>;
  using Muu = Eigen::Matrix<double, NU, NU>;
  using Vz = Eigen::Matrix<double, NZ, 1>;
  using Vu = Eigen::Matrix<double, NU, 1>;
  using MatRZ = Eigen::Matrix<double, MaxRows, NZ>;
  using VecR = Eigen::Matrix<double, MaxRows, 1>;
  using MatZW = Eigen::Matrix<double, NZ, Eigen::Dynamic>;

  explicit Condensing(int intervals)
      : N_(intervals),
        nw_(NZ + NU * intervals),
        A_(intervals),
        B_(intervals),
        c_(intervals),
        Rz_(intervals + 1, MatRZ::Zero()),
        r0_(intervals + 1, VecR::Zero()),
        Ru_(intervals, Muu::Zero()),
        q0_(intervals, Vu::Zero()),
        G_(intervals + 1, MatZW::Zero(NZ, nw_)),
        e_(intervals + 1, Vz::Zero()),
        Jt_(Eigen::MatrixXd::Zero(nw_, MaxRows * (intervals + 1))),
        r_(Eigen::VectorXd::Zero(MaxRows * (intervals + 1))),
        H_(Eigen::MatrixXd::Zero(nw_, nw_)),
        g_(Eigen::VectorXd::Zero(nw_)) {}

  int intervals() const { return N_; }
  int nw() const { return nw_; }
  /// Column of du_i in w.
  int uColumn(int i) const { return NZ + NU * i; }

  // Linearization, written by the caller in its preparation phase.
  Mzz& A(int i) { return A_[i]; }
  Mzu& B(int i) { return B_[i]; }
  Vz& c(int i) { return c_[i]; }
  /// State rows of node i (0..N); unused rows stay zero.
  MatRZ& Rz(int i) { return Rz_[i]; }
  VecR& r0(int i) { return r0_[i]; }
  /// Input rows of interval i (0..N-1).
  Muu& Ru(int i) { return Ru_[i]; }
  Vu& q0(int i) { return q0_[i]; }
  const MatRZ& Rz(int i) const { return Rz_[i]; }
  const VecR& r0(int i) const { return r0_[i]; }
  const Muu& Ru(int i) const { return Ru_[i]; }
  const Vu& q0(int i) const { return q0_[i]; }
  const Mzz& A(int i) const { return A_[i]; }
  const Mzu& B(int i) const { return B_[i]; }
  const Vz& c(int i) const { return c_[i]; }

  /// Builds G_i, e_i, J_i, H (both triangles) and g from the linearization. With
  /// `fixed_initial_state`, H's rows and columns of dz_0 are left zero (see the file comment).
  /// Without `mirror`, only H's lower triangle (diagonal included) is written, for a caller that
  /// copies H anyway and can mirror it in the same pass.
  void condense(bool fixed_initial_state = false, bool mirror = true) {
    G_[0].setZero();
    G_[0].template leftCols<NZ>().setIdentity();
    e_[0].setZero();
    // Column by column with fixed-size products: G_i has few columns, and a general matrix
    // product's packing would cost more than the arithmetic. Rows of A_i that are unit rows
    // (states that only integrate inputs, or constant parameters) carry G_i's row over
    // unchanged, exactly as the product would; only the other rows take a dot product.
    for (int i = 0; i < N_; ++i) {
      const int k = uColumn(i);          // nonzero columns of G_i: [0, k)
      const Mzz At = A_[i].transpose();  // a local copy (column r: row r of A_i)
      int dense[NZ];
      int nd;
      if constexpr (NZ == 6) {
        nd = kernels::nonUnitRows6(At.data(), dense, avx2_kernels_);
      } else {
        nd = kernels::nonUnitRows<NZ>(At.data(), dense);
      }
      if constexpr (NZ == 6) {
        if (nd < NZ) {
          kernels::propagateUnitRows6(At.data(), dense, nd, G_[i].data(), G_[i + 1].data(), k,
                                      avx2_kernels_);
          G_[i + 1].template middleCols<NU>(k) = B_[i];
          e_[i + 1].noalias() = A_[i] * e_[i];
          e_[i + 1] += c_[i];
          continue;
        }
      }
      if (nd == NZ) {
        const Mzz A = At.transpose();
        for (int c = 0; c < k; ++c) G_[i + 1].col(c).noalias() = A * G_[i].col(c);
      } else {
        for (int c = 0; c < k; ++c) {
          const Vz g = G_[i].col(c);
          auto out = G_[i + 1].col(c);
          out = g;
          for (int d = 0; d < nd; ++d) out(dense[d]) = At.col(dense[d]).dot(g);
        }
      }
      G_[i + 1].template middleCols<NU>(k) = B_[i];
      e_[i + 1].noalias() = A_[i] * e_[i];
      e_[i + 1] += c_[i];
    }
    // The state rows of every node, stacked and stored transposed, Jt = [Rz_0 G_0; ...]', and
    // their residuals r = r0_i + Rz_i e_i. Column c of node i's rows is Rz_i G_i(:, c); the
    // columns past uColumn(i) are zero from construction and never written.
    for (int i = 0; i <= N_; ++i) {
      const int k = uColumn(i);
      const MatRZ Rz = Rz_[i];
      for (int r = 0; r < MaxRows; ++r) {
        const Vz row = Rz.row(r).transpose();
        double* __restrict out = Jt_.col(MaxRows * i + r).data();
        // A row that reads one state (a position, an angle) is a scaled row of G_i, one that
        // reads two (a GPS fix through the heading, a position in the path frame) the sum of
        // two: the dot product with its zeros gives the same number, since in any order of
        // summation the zero products leave the two nonzero ones to one rounded sum.
        int nonzeros = 0, first = 0, last = 0;
        for (int l = 0; l < NZ; ++l) {
          if (row(l) != 0.0) {
            if (nonzeros == 0) first = l;
            ++nonzeros;
            last = l;
          }
        }
        const double* G = G_[i].data();
        if (nonzeros == 0) {
          for (int c = 0; c < k; ++c) out[c] = 0.0;
        } else if (nonzeros == 1) {
          const double v = row(last);
          for (int c = 0; c < k; ++c) out[c] = v * G[NZ * c + last];
        } else if (nonzeros == 2) {
          const double a = row(first), b = row(last);
          for (int c = 0; c < k; ++c) out[c] = a * G[NZ * c + first] + b * G[NZ * c + last];
        } else {
          for (int c = 0; c < k; ++c) out[c] = row.dot(G_[i].col(c));
        }
      }
      r_.template segment<MaxRows>(MaxRows * i) = r0_[i];
      r_.template segment<MaxRows>(MaxRows * i).noalias() += Rz_[i] * e_[i];
    }
    // H = J' J (lower triangle) and g = J' r over the staircase of J: the rows of node i are
    // zero past uColumn(i), so column b of H gathers only the nodes with uColumn(i) > b, and
    // each of them only over its nonzero columns. Rows of J in groups of four, as elementwise
    // updates over contiguous columns of Jt.
    const int rows = MaxRows * (N_ + 1);
    const std::ptrdiff_t ld = Jt_.rows();
    const std::ptrdiff_t ldh = H_.rows();
    const double* const Jt = Jt_.data();
    double* const H = H_.data();
    auto extent = [&](int row) { return uColumn(row / MaxRows); };  // nonzero columns of a row
    const int first_column = fixed_initial_state ? NZ : 0;
    for (int b = 0; b < first_column; ++b) H_.col(b).setZero();
    kernels::gatherStaircaseNormal(Jt, ld, rows, MaxRows, NZ, NU, first_column, nw_, H, ldh,
                                   avx2_kernels_);
    {
      double* g = g_.data();
      for (int a = 0; a < nw_; ++a) g[a] = 0.0;
      for (int r = 0; r < rows; ++r) kernels::addScaled(g, Jt + r * ld, r_(r), 0, extent(r));
    }
    for (int i = 0; i < N_; ++i) {
      const int k = uColumn(i);
      H_.template block<NU, NU>(k, k).noalias() += Ru_[i].transpose() * Ru_[i];
      g_.template segment<NU>(k).noalias() += Ru_[i].transpose() * q0_[i];
    }
    if (mirror) kernels::mirrorLower(H, ldh, nw_, avx2_kernels_);
  }

  /// g_u += (d g_u / d dz_0) dz_0 = J_u' (J_z dz_0) over the input entries g_u of g (size
  /// NU N): the dz_0 coupling of the gradient, what H's dz_0 columns would give (to rounding).
  /// Allocation-free.
  template <class Out>
  void addInitialStateGradient(const Vz& dz0, Out&& g_u) const {
    const int rows = MaxRows * (N_ + 1);
    const std::ptrdiff_t ld = Jt_.rows();
    const double* const Jt = Jt_.data();
    for (int r = 0; r < rows; ++r) {
      const double* c = Jt + r * ld;
      const double s = Eigen::Map<const Vz>(c).dot(dz0);  // row r of J times dz_0
      const int end = uColumn(r / MaxRows);
      for (int a = NZ; a < end; ++a) g_u(a - NZ) += s * c[a];
    }
  }

  /// z += G_i w over G_i's nonzero columns [0, uColumn(i)): each row's sum taken in column
  /// order from +0 and then added to z, the order of Eigen's product `z.noalias() += G_i * w`
  /// (its zero columns would add zero products), so the expansion has the product's bits in a
  /// build without fused multiply-adds, at the cost of the staircase's columns only.
  void addExpansion(int i, const Eigen::VectorXd& w, Vz& z) const {
    const double* G = G_[i].data();
    const int cols = uColumn(i);
    if constexpr (NZ == 6) {
      kernels::addColumns6(G, cols, w.data(), z.data(), avx2_kernels_);
    } else {
      kernels::addColumns<NZ>(G, cols, w.data(), z.data());
    }
  }

  /// Gather H on the four-lane kernels where the CPU has AVX2 (the default; the same bits as the
  /// two-lane ones, dispatched_kernels.h) or, with false, on the two-lane kernels.
  void setAvx2Kernels(bool on) { avx2_kernels_ = on; }

  const Eigen::MatrixXd& H() const { return H_; }
  const Eigen::VectorXd& g() const { return g_; }
  /// d z_i / d w (only the first uColumn(i) columns are nonzero).
  const MatZW& G(int i) const { return G_[i]; }
  /// Free response of node i to the gaps.
  const Vz& e(int i) const { return e_[i]; }
  /// State-row Jacobian of node i in w (MaxRows rows).
  auto J(int i) const { return Jt_.template middleCols<MaxRows>(MaxRows * i).transpose(); }

 private:
  int N_;
  int nw_;
  std::vector<Mzz> A_;
  std::vector<Mzu> B_;
  std::vector<Vz> c_;
  std::vector<MatRZ> Rz_;
  std::vector<VecR> r0_;
  std::vector<Muu> Ru_;
  std::vector<Vu> q0_;
  std::vector<MatZW> G_;
  std::vector<Vz> e_;
  Eigen::MatrixXd Jt_;  // stacked state-row Jacobians, transposed (a column per row)
  Eigen::VectorXd r_;   // stacked state-row residuals at dz = G w + e with w = 0
  Eigen::MatrixXd H_;
  Eigen::VectorXd g_;
  bool avx2_kernels_ = true;
};

}  // namespace ft::ocp
