// What the fused FITC passes (fitc_statistics.cl, fitc_gradient.cl) share: a work-item walks
// its row blocks ("steps") of TCLVM_FITC_ROWS data rows, 8 rows to a double8 ("lanes are
// rows"), recomputing the cross block K(Z, x_r) for the step's rows instead of storing any
// N x M matrix. The covariance is the squared-exponential family plus a constant:
//   K_uf(j, r) = variance exp(-0.5 sum_d w[d] (X(r, d) - Z(j, d))^2) + bias.
// Matrices from the host are column-major and padded to MP = M rounded up to 8 (zeros), so
// blocks of 4 rows of a matrix can be read without bounds checks. They arrive as one
// buffer per pass (one upload each):
//   fac  = L_uu^-1 (MP x MP) | L_uu^-T (MP x MP) | s = L_uu^-1 1 (MP) | w (q)
//   gfac = A^-1 (MP x MP) | -c^T (DP x MP) | -V alpha (MP x DP)  (the gradient pass only;
//          negated, so that their products are fitc_matvec's sums)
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
// 8-row groups whose accumulators a product keeps at once (fitc_matvec): the largest of 4,
// 2, 1 that divides the step's groups.
#define TCLVM_FITC_GBLOCK (TCLVM_FITC_GROUPS % 4 == 0 ? 4 : TCLVM_FITC_GROUPS % 2 == 0 ? 2 : 1)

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

// OUT(j, .) = start(j, .) + sum_l A(j, l) IN(l, .) for j < NO and every row of the step,
// l < NI, A column-major with leading dimension ld (at least NO rounded up to 4: rows read
// past NO are padding). start is INIT(j, .) (a lanes matrix; it may be OUT itself) when INIT
// is given, else init_scale init(j) when init is, else 0. shape 0: all l; 1: l <= j (A lower
// triangular); 2: l >= j (upper). Register blocking: 4 j x TCLVM_FITC_GBLOCK 8-row groups of
// accumulators per pass over l, sharing each load of IN among 4 j and each entry of A among
// the groups; the accumulators are independent sums, so the FMAs do not wait on each other's
// latency (4 alone keep one FMA unit of two busy). The triangular shapes sum over the block's
// union, the entries outside the triangle being A's exact zeros. A block's columns of A
// (4 x NI doubles) are read from memory once per step: at M = 500 the whole of A (2 MB) does
// not stream past every 8 rows. Each OUT(j, r) is summed over l in ascending order.
inline void fitc_matvec(const int NO, const int NI, const int ld, const int shape, __global const double* A,
                        __global const double* IN, __global double* OUT, __global const double* init,
                        const double init_scale, __global const double* INIT) {
  for (int j0 = 0; j0 < NO; j0 += 4) {
    const int lo = shape == 2 ? j0 : 0;
    const int hi = shape == 1 ? min(j0 + 4, NI) : NI;
    for (int g0 = 0; g0 < TCLVM_FITC_GROUPS; g0 += TCLVM_FITC_GBLOCK) {
      double8 acc[TCLVM_FITC_GBLOCK][4];
#pragma unroll
      for (int b = 0; b < TCLVM_FITC_GBLOCK; ++b)
#pragma unroll
        for (int i = 0; i < 4; ++i)
          acc[b][i] = INIT   ? vload8(0, INIT + (j0 + i) * TCLVM_FITC_ROWS + 8 * (g0 + b))
                      : init ? (double8)(init_scale * init[j0 + i])
                             : (double8)(0.0);
      for (int l = lo; l < hi; ++l) {
        __global const double* a = A + j0 + (long)l * ld;
        const double a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
#pragma unroll
        for (int b = 0; b < TCLVM_FITC_GBLOCK; ++b) {
          const double8 x = vload8(0, IN + l * TCLVM_FITC_ROWS + 8 * (g0 + b));
          acc[b][0] += a0 * x;
          acc[b][1] += a1 * x;
          acc[b][2] += a2 * x;
          acc[b][3] += a3 * x;
        }
      }
#pragma unroll
      for (int b = 0; b < TCLVM_FITC_GBLOCK; ++b) {
        __global double* o = OUT + j0 * TCLVM_FITC_ROWS + 8 * (g0 + b);
#pragma unroll
        for (int i = 0; i < 4; ++i)
          if (j0 + i < NO) vstore8(acc[b][i], 0, o + i * TCLVM_FITC_ROWS);
      }
    }
  }
}

// ROWS(r, j) = S(j, r) for the step (ROWS row-major with leading dimension MP, zero past M):
// the layout fitc_rank_update reads its right operand in.
inline void fitc_transpose(const int M, const int MP, __global const double* S, __global double* ROWS) {
  for (int r = 0; r < TCLVM_FITC_ROWS; ++r)
    for (int j = 0; j < MP; ++j) ROWS[r * MP + j] = j < M ? S[j * TCLVM_FITC_ROWS + r] : 0.0;
}

// One tile of fitc_rank_update: rows j0..j0+3 of C by NV 8-column blocks from l0 (NV <= 4,
// a constant where it is called: the tile's 4 x NV accumulators stay in registers).
inline __attribute__((always_inline)) void fitc_rank_tile(const int M, const int LP, const int j0, const int l0,
                                                          const int NV, __global const double* AT,
                                                          __global const double* B, __global double* C) {
  double8 c[4][4];
#pragma unroll
  for (int i = 0; i < 4; ++i)
#pragma unroll
    for (int v = 0; v < 4; ++v) c[i][v] = 0;
  for (int r = 0; r < TCLVM_FITC_ROWS; ++r) {
    __global const double* a = AT + j0 * TCLVM_FITC_ROWS + r;
    const double a0 = a[0], a1 = a[TCLVM_FITC_ROWS], a2 = a[2 * TCLVM_FITC_ROWS], a3 = a[3 * TCLVM_FITC_ROWS];
#pragma unroll
    for (int v = 0; v < NV; ++v) {
      const double8 b = vload8(0, B + r * LP + l0 + 8 * v);
      c[0][v] += a0 * b;
      c[1][v] += a1 * b;
      c[2][v] += a2 * b;
      c[3][v] += a3 * b;
    }
  }
#pragma unroll
  for (int i = 0; i < 4; ++i)
    if (j0 + i < M)
#pragma unroll
      for (int v = 0; v < NV; ++v) {
        __global double* o = C + (long)(j0 + i) * LP + l0 + 8 * v;
        vstore8(vload8(0, o) + c[i][v], 0, o);
      }
}

// C(j, l) += sum_r AT(j, r) B(r, l) over the step's rows, for j < M and l < LP (a multiple
// of 8); C row-major (element (j, l) at j * LP + l), B row-major with leading dimension LP.
// upper != 0: only the 8-column blocks that reach l >= j (C symmetric; the host mirrors).
// Register blocking: tiles of 4 j x 32 l (16 independent accumulators sharing each load),
// then 4 j x 8 l for the columns left. Each C(j, l) sums its rows in ascending order.
inline void fitc_rank_update(const int M, const int LP, const int upper, __global const double* AT,
                             __global const double* B, __global double* C) {
  for (int j0 = 0; j0 < M; j0 += 4) {
    int l0 = upper ? (j0 / 8) * 8 : 0;
    for (; l0 + 32 <= LP; l0 += 32) fitc_rank_tile(M, LP, j0, l0, 4, AT, B, C);
    for (; l0 < LP; l0 += 8) fitc_rank_tile(M, LP, j0, l0, 1, AT, B, C);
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
