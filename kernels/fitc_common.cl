// What the fused FITC passes (fitc_statistics.cl, fitc_gradient.cl) share: a work-item walks
// its row blocks ("steps") of TCLVM_FITC_ROWS data rows, 8 rows to a double8 ("lanes are
// rows"), recomputing the cross block K(Z, x_r) for the step's rows instead of storing any
// N x M matrix. The covariance is the squared-exponential family plus a constant:
//   K_uf(j, r) = variance exp(-0.5 sum_d w[d] (X(r, d) - Z(j, d))^2) + bias.
// Matrices from the host are column-major and padded to MP = M rounded up to 8 (zeros), so
// blocks of 4 rows of a matrix can be read without bounds checks. They arrive as one
// buffer per pass (one upload each):
//   fac  = L_uu^-1 (MP x MP) | L_uu^-T (MP x MP) | s = L_uu^-1 1 (MP) | w (q)
//   gfac = A^-1 (MP x MP) | c (MP x DP) | V alpha (MP x DP)      (the gradient pass only)
//
// Per-work-item workspace ("lanes" layout: element (j, r) at j * TCLVM_FITC_ROWS + r, the
// step's 8-row groups contiguous) lives in global memory, TCLVM_FITC_ROWS x (a few MP) doubles
// per work-item: nothing grows with N.
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

// ---- tuning knobs (the launcher passes them; defaults per device class: tuning.cpp) ----
#ifndef TCLVM_FITC_ROWS
#define TCLVM_FITC_ROWS 32  // rows per step of a work-item (a multiple of 8)
#endif
#ifndef TCLVM_FITC_QMAX
#define TCLVM_FITC_QMAX 8   // the largest latent dimension q the passes take (registers)
#endif
#define TCLVM_FITC_GROUPS (TCLVM_FITC_ROWS / 8)

// Rows [r0, r0 + 8) of column `col` of an n-row column-major matrix; 0 past row n.
inline double8 fitc_load8(__global const double* col, const long r0, const long n) {
  if (r0 + 8 <= n) return vload8(0, col + r0);
  double t[8];
  for (int i = 0; i < 8; ++i) t[i] = r0 + i < n ? col[r0 + i] : 0.0;
  return vload8(0, t);
}

// The inverse of fitc_load8: writes only rows below n.
inline void fitc_store8(const double8 v, __global double* col, const long r0, const long n) {
  if (r0 + 8 <= n) {
    vstore8(v, 0, col + r0);
    return;
  }
  double t[8];
  vstore8(v, 0, t);
  for (int i = 0; i < 8; ++i)
    if (r0 + i < n) col[r0 + i] = t[i];
}

// 1 for rows below n, 0 for the padding rows of the last step.
inline double8 fitc_mask8(const long r0, const long n) {
  double t[8];
  for (int i = 0; i < 8; ++i) t[i] = r0 + i < n ? 1.0 : 0.0;
  return vload8(0, t);
}

inline double fitc_hsum8(const double8 v) {
  const double4 a = v.lo + v.hi;
  const double2 b = a.lo + a.hi;
  return b.x + b.y;
}

// XT(d, .) = X(r0.., d), then KT(j, .) = the squared-exponential part of K_uf(j, r0..) for
// one 8-row group `g` of the step (the bias is added through s = L_uu^-1 1 in fitc_matvec).
inline void fitc_cross8(const int g, const long r0, const long N, const int M, const int q,
                        __global const double* X, __global const double* Z, __global const double* w,
                        const double variance, __global double* XT, __global double* KT) {
  for (int d = 0; d < q; ++d)
    vstore8(fitc_load8(X + (long)d * N, r0, N), 0, XT + d * TCLVM_FITC_ROWS + 8 * g);
  for (int j = 0; j < M; ++j) {
    double8 r2 = 0;
    for (int d = 0; d < q; ++d) {
      const double8 diff = vload8(0, XT + d * TCLVM_FITC_ROWS + 8 * g) - Z[j + (long)d * M];
      r2 += w[d] * diff * diff;
    }
    vstore8(variance * exp(-0.5 * r2), 0, KT + j * TCLVM_FITC_ROWS + 8 * g);
  }
}

// OUT(j, .) = init(j) + sum_l A(j, l) IN(l, .) for j < M and every row of the step, A
// column-major with leading dimension MP. shape 0: all l; 1: l <= j (A lower triangular);
// 2: l >= j (upper). Four j at a time share each load of IN (register blocking); the
// triangular shapes sum over the block's union, the entries outside the triangle being A's
// exact zeros. The step's 8-row groups run inside the loop over j blocks, so that the
// block's columns of A (4 x M doubles) are read from memory once per step and from cache for
// the other groups: at M = 500 the whole of A (2 MB) no longer streams past every 8 rows.
// Each OUT(j, r) is summed over l in ascending order, as before this blocking.
inline void fitc_matvec(const int M, const int MP, const int shape, __global const double* A,
                        __global const double* IN, __global double* OUT, __global const double* init,
                        const double init_scale) {
  for (int j0 = 0; j0 < M; j0 += 4) {
    const int lo = shape == 2 ? j0 : 0;
    const int hi = shape == 1 ? min(j0 + 4, M) : M;
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
      double8 a0 = 0, a1 = 0, a2 = 0, a3 = 0;
      if (init) {
        a0 = init_scale * init[j0];
        a1 = init_scale * init[j0 + 1];
        a2 = init_scale * init[j0 + 2];
        a3 = init_scale * init[j0 + 3];
      }
      for (int l = lo; l < hi; ++l) {
        const double8 x = vload8(0, IN + l * TCLVM_FITC_ROWS + 8 * g);
        __global const double* a = A + j0 + (long)l * MP;
        a0 += a[0] * x;
        a1 += a[1] * x;
        a2 += a[2] * x;
        a3 += a[3] * x;
      }
      __global double* o = OUT + j0 * TCLVM_FITC_ROWS + 8 * g;
      vstore8(a0, 0, o);
      if (j0 + 1 < M) vstore8(a1, 0, o + TCLVM_FITC_ROWS);
      if (j0 + 2 < M) vstore8(a2, 0, o + 2 * TCLVM_FITC_ROWS);
      if (j0 + 3 < M) vstore8(a3, 0, o + 3 * TCLVM_FITC_ROWS);
    }
  }
}

// ROWS(r, j) = S(j, r) for the step (ROWS row-major with leading dimension MP, zero past M):
// the layout fitc_rank_update reads its right operand in.
inline void fitc_transpose(const int M, const int MP, __global const double* S, __global double* ROWS) {
  for (int r = 0; r < TCLVM_FITC_ROWS; ++r)
    for (int j = 0; j < MP; ++j) ROWS[r * MP + j] = j < M ? S[j * TCLVM_FITC_ROWS + r] : 0.0;
}

// C(j, l) += sum_r AT(j, r) B(r, l) over the step's rows, for j < M and l < LP (a multiple
// of 8); C row-major (element (j, l) at j * LP + l), B row-major with leading dimension LP.
// upper != 0: only the 8-column blocks that reach l >= j (C symmetric; the host mirrors).
// Register blocking: 4 j x 8 l accumulators per pass over the rows.
inline void fitc_rank_update(const int M, const int LP, const int upper, __global const double* AT,
                             __global const double* B, __global double* C) {
  for (int j0 = 0; j0 < M; j0 += 4) {
    for (int l0 = upper ? (j0 / 8) * 8 : 0; l0 < LP; l0 += 8) {
      double8 c0 = 0, c1 = 0, c2 = 0, c3 = 0;
      for (int r = 0; r < TCLVM_FITC_ROWS; ++r) {
        const double8 b = vload8(0, B + r * LP + l0);
        __global const double* a = AT + j0 * TCLVM_FITC_ROWS + r;
        c0 += a[0] * b;
        c1 += a[TCLVM_FITC_ROWS] * b;
        c2 += a[2 * TCLVM_FITC_ROWS] * b;
        c3 += a[3 * TCLVM_FITC_ROWS] * b;
      }
      __global double* c = C + (long)j0 * LP + l0;
      vstore8(vload8(0, c) + c0, 0, c);
      if (j0 + 1 < M) vstore8(vload8(0, c + LP) + c1, 0, c + LP);
      if (j0 + 2 < M) vstore8(vload8(0, c + 2 * LP) + c2, 0, c + 2 * LP);
      if (j0 + 3 < M) vstore8(vload8(0, c + 3 * LP) + c3, 0, c + 3 * LP);
    }
  }
}

// out[e] = sum_p partial[p * stride + e] for e < count: the work-items' partials, added in
// a fixed order (deterministic); one work-item per entry. With min_pair != 0, work-item
// `count` also writes out[count], out[count + 1] = the pair (value, row) of the partials'
// with the smallest (or a NaN) value: the statistics pass's lambda check.
__kernel void tclvm_fitc_sum_partials(const long count, const int parts, const long stride, const int min_pair,
                                      __global const double* partial, __global double* out) {
  const long e = get_global_id(0);
  if (e < count) {
    double acc = 0;
    for (int p = 0; p < parts; ++p) acc += partial[p * stride + e];
    out[e] = acc;
  } else if (e == count && min_pair) {
    double v = INFINITY, row = -1;
    for (int p = 0; p < parts && !isnan(v); ++p) {
      const double pv = partial[p * stride + count];
      if (isnan(pv) || pv < v) {
        v = pv;
        row = partial[p * stride + count + 1];
      }
    }
    out[count] = v;
    out[count + 1] = row;
  }
}
