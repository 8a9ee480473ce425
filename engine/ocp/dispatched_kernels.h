#pragma once
// The loops that run longest over short contiguous columns: the two of the preparation phases,
// the QP's factorization and the condensing's H = J'J, and the QP's triangular products, which
// every solve and every added constraint takes; each compiled twice (dispatched_bodies.inc):
// with the two-lane kernels of dense_kernels.h, and on x86-64 under the AVX2 target with kernels
// four lanes wide, chosen at run time by what the CPU has. AVX2 without FMA rounds every product
// and sum as the two-lane kernels do, in the same order, so both paths give the same bits
// (docs/design.md, section 6). The condensing's loops over the six rows of the tractor's model
// (the unit rows of A_i, G's propagation, the expansion) and H's mirror have a two-lane and an
// AVX2 body each, written apart, with the same expression for every entry. `avx2 = false`
// forces the two-lane path (for the tests that check exactly that).

#include <cstddef>

namespace ft::ocp::kernels {

/// True where the four-lane path is compiled in and the CPU has AVX2.
bool avx2Available();

/// Left-looking Cholesky H = L L' of the n x n lower triangle of H, then J0 = L^{-T} and its
/// transpose J0t (column-major, leading dimensions ldh, ld, ldj, ldt; J0's lower and J0t's upper
/// triangle are not written), and the sum of J0's squared entries (its Frobenius norm squared;
/// both paths sum them in the same order). Returns false at the first pivot that is not above
/// `tolerance` times its diagonal entry of H, with none of the columns of L, J0 and rows of J0t
/// from that pivot's on written and the sum not set.
bool choleskyAndInverse(const double* H, std::ptrdiff_t ldh, int n, double tolerance, double* L,
                        std::ptrdiff_t ld, double* J0, std::ptrdiff_t ldj, double* J0t,
                        std::ptrdiff_t ldt, double* j0_squared_norm, bool avx2 = true);

/// choleskyAndInverse in two halves, for a caller that may not need J0: cholesky() writes L
/// alone (the same bits, the same failure) and the reciprocals 1 / L(k, k) that scaled its
/// columns into inv_diag (size n), inverseOfCholesky() then J0, J0t and the sum of J0's squares
/// from that L and inv_diag (the same bits as choleskyAndInverse's).
bool cholesky(const double* H, std::ptrdiff_t ldh, int n, double tolerance, double* L,
              std::ptrdiff_t ld, double* inv_diag, bool avx2 = true);
void inverseOfCholesky(const double* L, std::ptrdiff_t ld, int n, const double* inv_diag,
                       double* J0, std::ptrdiff_t ldj, double* J0t, std::ptrdiff_t ldt,
                       double* j0_squared_norm, bool avx2 = true);

/// x = (L L')^{-1} g for the lower triangle L of cholesky() and its inv_diag: forward
/// substitution by columns of L into y (workspace, size n), then back substitution by its columns
/// as dot products in a fixed order (both paths give the same bits). x must not alias g or y.
void choleskySolve(const double* L, std::ptrdiff_t ld, int n, const double* inv_diag,
                   const double* g, double* y, double* x, bool avx2 = true);

/// Columns [first_column, nw) of the lower triangle of H = J' J, where J has `rows` rows, stored
/// transposed (Jt, column r is row r of J, leading dimension ld), and row r is zero past its first
/// nz + nu (r / rows_per_node) entries (a staircase). Rows in groups of four, as elementwise
/// updates over contiguous columns; H's columns left of first_column are not written.
void gatherStaircaseNormal(const double* Jt, std::ptrdiff_t ld, int rows, int rows_per_node, int nz,
                           int nu, int first_column, int nw, double* H, std::ptrdiff_t ldh,
                           bool avx2 = true);

/// The rows of the 6 x 6 A that are not unit rows, in increasing order, written to `dense`;
/// returns their count. At holds A transposed (column-major: row r of A is At[6 r .. 6 r + 5]).
/// An entry compares as `!=` does: a NaN makes its row dense, -0 equals 0.
int nonUnitRows6(const double* At, int* dense, bool avx2 = true);

/// Columns [0, k) of Gn = A G for a 6-row G (column-major, leading dimension 6), where A is the
/// identity but for the nd rows listed in `dense` (At holds A transposed, column-major: row r of
/// A is At[6 r .. 6 r + 5]). Every column of G is copied and its dense rows replaced by
/// (a0 g0 + (a2 g2 + a4 g4)) + (a1 g1 + (a3 g3 + a5 g5)), the association of Eigen's 6-vector
/// dot on two-lane packets, so the entries have the bits of the column-by-column `.dot()` in the
/// portable build. Both paths give the same bits (each lane evaluates one column's expression).
void propagateUnitRows6(const double* At, const int* dense, int nd, const double* G, double* Gn,
                        int k, bool avx2 = true);

/// z += G w over the first `cols` columns of the 6-row G (column-major, leading dimension 6):
/// each row's sum taken in column order from +0, s_r = G(r, c) w_c + s_r, and then z_r = z_r +
/// s_r, on both paths (each lane is one row).
void addColumns6(const double* G, int cols, const double* w, double* z, bool avx2 = true);

/// The strict upper triangle of the n x n column-major H (leading dimension ldh) set to the
/// transpose of its strict lower triangle (copies only: both paths give the same bits).
void mirrorLower(double* H, std::ptrdiff_t ldh, int n, bool avx2 = true);

/// out = M v for the n x n lower (`lower`) or upper triangle of the column-major M (leading
/// dimension ld; the other triangle's stored zeros are read in the groups of four columns that
/// straddle the diagonal). v may be known to be zero before entry `first`; 0 if not.
void triangularTimes(const double* M, std::ptrdiff_t ld, int n, const double* v, double* out,
                     bool lower, int first = 0, bool avx2 = true);

}  // namespace ft::ocp::kernels
