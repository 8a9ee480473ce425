// The bodies of the functions of dispatched_kernels.h. dispatched_kernels.cc includes this file
// twice: once with the baseline kernels of dense_kernels.h and once, under the AVX2 target, with
// kernels four lanes wide. Every entry is computed by the same expression in both, so the two give
// the same bits. Before each inclusion the includer defines the namespace alias `K` for the
// kernels and opens the namespace the functions land in.

inline bool choleskyAndInverse(const double* H, std::ptrdiff_t ldh, int n, double tolerance,
                               double* L, std::ptrdiff_t ld, double* J0, std::ptrdiff_t ldj,
                               double* J0t, std::ptrdiff_t ldt) {
  // Column k of L is column k of H less the combination of the previous columns with the
  // weights L(k, 0..k-1), taken four columns at a time as elementwise updates over contiguous
  // columns (vectorized without reassociating any sum), then scaled.
  for (int k = 0; k < n; ++k) {
    double* __restrict y = L + k * ld;
    const double* h = H + k * ldh;
    K::copy(y, h, k, n);
    int j = 0;
    for (; j + 4 <= k; j += 4) {
      const double* __restrict c0 = L + j * ld;
      const double* __restrict c1 = c0 + ld;
      const double* __restrict c2 = c1 + ld;
      const double* __restrict c3 = c2 + ld;
      K::subCombination4(y, c0, c1, c2, c3, c0[k], c1[k], c2[k], c3[k], k, n);
    }
    for (; j < k; ++j) {
      const double* c = L + j * ld;
      K::subScaled(y, c, c[k], k, n);
    }
    const double pivot = y[k];
    const double hkk = h[k];
    if (!(hkk > 0.0) || !(pivot > tolerance * hkk)) return false;
    const double lkk = std::sqrt(pivot);
    const double inv = 1.0 / lkk;
    y[k] = lkk;
    K::scale(y, inv, k + 1, n);
  }

  // Row k of L^{-1} is (e_k' - sum_{j<k} L(k, j) row j of L^{-1}) / L(k, k), so column k of J0
  // is the same combination of the previous (contiguous) columns of J0, again four at a time.
  // Row k of J0' is written as column k of J0 is finished. Below the diagonal J0 and above it
  // J0' hold zeros from construction: nothing ever writes there (any n).
  for (int k = 0; k < n; ++k) {
    double* __restrict y = J0 + k * ldj;
    for (int i = 0; i < k; ++i) y[i] = 0.0;
    int j = 0;
    for (; j + 4 <= k; j += 4) {
      const double* __restrict c0 = J0 + j * ldj;
      const double* __restrict c1 = c0 + ldj;
      const double* __restrict c2 = c1 + ldj;
      const double* __restrict c3 = c2 + ldj;
      K::subCombination4(y, c0, c1, c2, c3, L[k + j * ld], L[k + (j + 1) * ld],
                         L[k + (j + 2) * ld], L[k + (j + 3) * ld], 0, j + 4);
    }
    for (; j < k; ++j) K::subScaled(y, J0 + j * ldj, L[k + j * ld], 0, j + 1);
    const double inv = 1.0 / L[k + k * ld];
    K::scale(y, inv, 0, k);
    y[k] = inv;
    double* t = J0t + k;
    for (int i = 0; i <= k; ++i) t[i * ldt] = y[i];
  }
  return true;
}

inline void gatherStaircaseNormal(const double* Jt, std::ptrdiff_t ld, int rows, int rows_per_node,
                                  int nz, int nu, int first_column, int nw, double* H,
                                  std::ptrdiff_t ldh) {
  // Row r of J (column r of Jt) is nonzero in its first nz + nu (r / rows_per_node) entries.
  auto extent = [&](int r) { return nz + nu * (r / rows_per_node); };
  for (int b = first_column; b < nw; ++b) {
    double* __restrict h = H + b * ldh;
    for (int a = b; a < nw; ++a) h[a] = 0.0;
    // First node whose rows reach column b.
    const int first = b < nz ? 0 : (b - nz) / nu + 1;
    int r = rows_per_node * first;
    for (; r + 4 <= rows; r += 4) {
      const double* __restrict c0 = Jt + r * ld;
      const double* __restrict c1 = c0 + ld;
      const double* __restrict c2 = c1 + ld;
      const double* __restrict c3 = c2 + ld;
      K::addCombination4(h, c0, c1, c2, c3, c0[b], c1[b], c2[b], c3[b], b, extent(r + 3));
    }
    for (; r < rows; ++r) {
      const double* c = Jt + r * ld;
      K::addScaled(h, c, c[b], b, extent(r));
    }
  }
}
