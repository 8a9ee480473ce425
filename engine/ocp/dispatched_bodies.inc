// The bodies of the functions of dispatched_kernels.h. dispatched_kernels.cc includes this file
// twice: once with the baseline kernels of dense_kernels.h and once, under the AVX2 target, with
// kernels four lanes wide. Every entry is computed by the same expression in both, so the two give
// the same bits. Before each inclusion the includer defines the namespace alias `K` for the
// kernels and opens the namespace the functions land in.

// Column k of L: column k of H less the combination of the previous columns with the weights
// L(k, 0..k-1), taken four columns at a time as elementwise updates over contiguous columns
// (vectorized without reassociating any sum), then scaled by the reciprocal of its pivot's root,
// which it returns (0 for a pivot that is not above tolerance * H(k, k): the column is then
// left unscaled). This and inverseColumn() are inlined whatever the compiler's heuristics say:
// the combined kernel's overlap of the two depends on it (2 % of the MHE's preparation).
__attribute__((always_inline)) inline double choleskyColumn(const double* H, std::ptrdiff_t ldh,
                                                            int n, double tolerance, double* L,
                                                            std::ptrdiff_t ld, int k) {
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
  if (!(hkk > 0.0) || !(pivot > tolerance * hkk)) return 0.0;
  const double lkk = std::sqrt(pivot);
  const double inv = 1.0 / lkk;
  y[k] = lkk;
  K::scale(y, inv, k + 1, n);
  return inv;
}

// Column k of J0 = L^{-T} and row k of J0t, with inv = 1 / L(k, k): row k of L^{-1} is
// (e_k' - sum_{j<k} L(k, j) row j of L^{-1}) / L(k, k), so column k of J0 is the same combination
// of the previous (contiguous) columns of J0, four at a time. It reads only row k of L's first
// k + 1 columns. Its squares are summed into sq[4] by the entry's row modulo four (independent
// chains of additions; scalar code, so both paths sum alike). Below the diagonal J0 and above it
// J0t hold zeros from construction: nothing ever writes there (any n).
__attribute__((always_inline)) inline void inverseColumn(const double* L, std::ptrdiff_t ld,
                                                         double* J0, std::ptrdiff_t ldj,
                                                         double* J0t, std::ptrdiff_t ldt, int k,
                                                         double inv, double* sq) {
  double* __restrict z = J0 + k * ldj;
  for (int i = 0; i < k; ++i) z[i] = 0.0;
  int j = 0;
  for (; j + 4 <= k; j += 4) {
    const double* __restrict c0 = J0 + j * ldj;
    const double* __restrict c1 = c0 + ldj;
    const double* __restrict c2 = c1 + ldj;
    const double* __restrict c3 = c2 + ldj;
    K::subCombination4(z, c0, c1, c2, c3, L[k + j * ld], L[k + (j + 1) * ld],
                       L[k + (j + 2) * ld], L[k + (j + 3) * ld], 0, j + 4);
  }
  for (; j < k; ++j) K::subScaled(z, J0 + j * ldj, L[k + j * ld], 0, j + 1);
  K::scale(z, inv, 0, k);
  z[k] = inv;
  double* t = J0t + k;
  int i = 0;
  for (; i + 4 <= k + 1; i += 4) {
    t[i * ldt] = z[i];
    t[(i + 1) * ldt] = z[i + 1];
    t[(i + 2) * ldt] = z[i + 2];
    t[(i + 3) * ldt] = z[i + 3];
    sq[0] += z[i] * z[i];
    sq[1] += z[i + 1] * z[i + 1];
    sq[2] += z[i + 2] * z[i + 2];
    sq[3] += z[i + 3] * z[i + 3];
  }
  for (; i <= k; ++i) {
    t[i * ldt] = z[i];
    sq[i % 4] += z[i] * z[i];
  }
}

inline bool choleskyAndInverse(const double* H, std::ptrdiff_t ldh, int n, double tolerance,
                               double* L, std::ptrdiff_t ld, double* J0, std::ptrdiff_t ldj,
                               double* J0t, std::ptrdiff_t ldt, double* j0_squared_norm) {
  // Column k of J0 right after column k of L: the two chains of dependent operations (each
  // column of L waits for the square root and the division of the one before) then overlap in
  // the processor instead of running one after the other, with every entry's operations those
  // of cholesky() and inverseOfCholesky().
  double sq[4] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < n; ++k) {
    const double inv = choleskyColumn(H, ldh, n, tolerance, L, ld, k);
    if (inv == 0.0) return false;
    inverseColumn(L, ld, J0, ldj, J0t, ldt, k, inv, sq);
  }
  *j0_squared_norm = (sq[0] + sq[1]) + (sq[2] + sq[3]);
  return true;
}

inline bool cholesky(const double* H, std::ptrdiff_t ldh, int n, double tolerance, double* L,
                     std::ptrdiff_t ld, double* inv_diag) {
  for (int k = 0; k < n; ++k) {
    inv_diag[k] = choleskyColumn(H, ldh, n, tolerance, L, ld, k);
    if (inv_diag[k] == 0.0) return false;
  }
  return true;
}

inline void inverseOfCholesky(const double* L, std::ptrdiff_t ld, int n, const double* inv_diag,
                              double* J0, std::ptrdiff_t ldj, double* J0t, std::ptrdiff_t ldt,
                              double* j0_squared_norm) {
  double sq[4] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < n; ++k) inverseColumn(L, ld, J0, ldj, J0t, ldt, k, inv_diag[k], sq);
  *j0_squared_norm = (sq[0] + sq[1]) + (sq[2] + sq[3]);
}

inline void choleskySolve(const double* L, std::ptrdiff_t ld, int n, const double* inv_diag,
                          const double* g, double* y, double* x) {
  // L y = g by columns: y_j times 1 / L(j, j), then subtracted from the rows below as an
  // elementwise update over column j.
  K::copy(y, g, 0, n);
  for (int j = 0; j < n; ++j) {
    y[j] = y[j] * inv_diag[j];
    K::subScaled(y, L + j * ld, y[j], j + 1, n);
  }
  // L' x = y by rows of L' (columns of L): x_i = (y_i - sum_{j > i} L(j, i) x_j) / L(i, i), in
  // scalar code on both paths. The terms j > i + 1 are summed first, in four partial sums by
  // (j - i - 2) modulo four, so that only the last term waits for x_{i+1}.
  for (int i = n - 1; i >= 0; --i) {
    const double* c = L + i * ld;
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    int j = i + 2;
    for (; j + 4 <= n; j += 4) {
      s[0] += c[j] * x[j];
      s[1] += c[j + 1] * x[j + 1];
      s[2] += c[j + 2] * x[j + 2];
      s[3] += c[j + 3] * x[j + 3];
    }
    for (int k = 0; j < n; ++j, ++k) s[k] += c[j] * x[j];
    double r = y[i] - ((s[0] + s[1]) + (s[2] + s[3]));
    if (i + 1 < n) r -= c[i + 1] * x[i + 1];
    x[i] = r * inv_diag[i];
  }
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

inline void triangularTimes(const double* M, std::ptrdiff_t ld, int n, const double* v, double* out,
                            bool lower, int first) {
  // Columns four at a time as elementwise updates over the rows where any of them is nonzero
  // (rows j..n-1 of a lower triangle, 0..j+3 of an upper one; the zeros of the other triangle
  // are stored), each row's sum from +0; a v known to be zero before `first` skips the groups of
  // four before the one holding `first` (they would add zero products to sums that start at +0).
  double* __restrict y = out;
  for (int i = 0; i < n; ++i) y[i] = 0.0;
  int j = first / 4 * 4;
  for (; j + 4 <= n; j += 4) {
    const double* __restrict c0 = M + j * ld;
    const double* __restrict c1 = c0 + ld;
    const double* __restrict c2 = c1 + ld;
    const double* __restrict c3 = c2 + ld;
    K::addCombination4(y, c0, c1, c2, c3, v[j], v[j + 1], v[j + 2], v[j + 3], lower ? j : 0,
                       lower ? n : j + 4);
  }
  for (; j < n; ++j) K::addScaled(y, M + j * ld, v[j], lower ? j : 0, lower ? n : j + 1);
}
