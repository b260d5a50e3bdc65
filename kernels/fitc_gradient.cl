// The FITC gradient pass (likelihood/fitc_likelihood.cpp, stage 4) fused: a second pass over
// the data rows that recomputes K_uf and v_r = L_uu^-1 K_u,r for a step of rows and, with the
// combined factors A^-1, c and V alpha of the statistics, forms per row
//   alpha_r = (y_r - c^T v_r) / lambda_r,  h_r = v_r^T A^-1 v_r,
//   w_r = D/2 h_r / lambda_r^2 + |alpha_r|^2 / 2,  g_r = D / (2 lambda_r) - w_r,
//   G_uf(:, r) = L_uu^-T (D A^-1 v_r / lambda_r - 2 g_r v_r - (V alpha) alpha_r),
// then contracts G_uf with the squared-exponential block back to X (its rows: written), to Z
// and to the kernel's weights, variance and bias (partials), and accumulates
//   VwV = sum_r w_r v_r v_r^T  and  sum_r g_r.
// g_r goes to `gvec` (for the covariance's diag gradient) and, when dY is non-null,
// alpha_r to dY (= dL/dY, N x D column-major).
//
// Launch geometry as tclvm_fitc_statistics (fitc_statistics.cl). Partial of work-item p:
//   VwV (M x MP, row-major, upper blocks) | dZ (M x q, column-major) | dL/dw (q) |
//   sum G K_rbf | sum G | sum g
__kernel void tclvm_fitc_gradient(const long N, const int M, const int MP, const int D, const int DP,
                                  const int q, __global const double* X, __global const double* Z,
                                  __global const double* fac, const double variance, const double bias,
                                  __global const double* dKff, const double inv_beta,
                                  __global const double* Y, __global const double* gfac, __global double* dX,
                                  __global double* gvec, __global double* dY,
                                  __global double* work, const long wstride,
                                  __global double* partial, const long pstride) {
  const int p = get_global_id(0), P = get_global_size(0);
  __global const double* Linv = fac;
  __global const double* LinvT = fac + MP * MP;
  __global const double* s = fac + 2 * MP * MP;
  __global const double* w = s + MP;
  __global const double* Ainv = gfac;
  __global const double* c = gfac + MP * MP;
  __global const double* Valpha = c + MP * DP;
  const long RS = TCLVM_FITC_ROWS;
  __global double* XT = work + p * wstride;      // QMAX x ROWS: x
  __global double* KT = XT + TCLVM_FITC_QMAX * RS;  // MP x ROWS: K_uf (sq.-exp. part)
  __global double* VT = KT + MP * RS;             // v
  __global double* HT = VT + MP * RS;             // A^-1 v
  __global double* RT = HT + MP * RS;             // L_uu^T G_uf
  __global double* GT = RT + MP * RS;             // G_uf
  __global double* WT = GT + MP * RS;             // w v
  __global double* AT = WT + MP * RS;             // DP x ROWS: alpha
  __global double* WR = AT + DP * RS;             // ROWS x MP: w v, row-major
  __global double* VwV = partial + p * pstride;
  __global double* dZ = VwV + (long)M * MP;
  __global double* dw = dZ + (long)M * q;
  __global double* scal = dw + q;
  for (long e = 0; e < (long)M * (MP + q) + q + 3; ++e) VwV[e] = 0;
  const double Dd = D;
  double8 sum_t = 0, sum_G = 0, sum_g = 0, dw8[TCLVM_FITC_QMAX];
  for (int d = 0; d < TCLVM_FITC_QMAX; ++d) dw8[d] = 0;
  const long steps = (N + RS - 1) / RS;
  for (long step = p; step < steps; step += P) {
    // The matrix products over the whole step (fitc_matvec: A read once per step), the
    // per-row work between them group by group.
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) fitc_cross8(g, step * RS + 8 * g, N, M, q, X, Z, w, variance, XT, KT);
    fitc_matvec(M, MP, 1, Linv, KT, VT, s, bias);  // v = L_uu^-1 (K_rbf + bias 1)
    fitc_matvec(M, MP, 0, Ainv, VT, HT, 0, 0.0);   // A^-1 v
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
      const long r0 = step * RS + 8 * g, o = 8 * g;
      double8 qd = 0, h = 0;
      for (int j = 0; j < M; ++j) {
        const double8 v = vload8(0, VT + j * RS + o);
        qd += v * v;
        h += v * vload8(0, HT + j * RS + o);
      }
      const double8 mask = fitc_mask8(r0, N);
      const double8 lambda = select((double8)1.0, fitc_load8(dKff, r0, N) - qd + inv_beta, mask > 0);
      const double8 inv = mask / lambda;  // 0 on padding rows: every term below vanishes there
      double8 aa = 0;
      for (int d0 = 0; d0 < D; d0 += 4) {  // alpha, 4 outputs at a time (c is zero past D)
        double8 a[4];
        for (int i = 0; i < 4; ++i) a[i] = d0 + i < D ? fitc_load8(Y + (long)(d0 + i) * N, r0, N) : (double8)(0.0);
        for (int j = 0; j < M; ++j) {
          const double8 v = vload8(0, VT + j * RS + o);
          __global const double* cj = c + j + (long)d0 * MP;
          a[0] -= cj[0] * v;
          a[1] -= cj[MP] * v;
          a[2] -= cj[2 * MP] * v;
          a[3] -= cj[3 * MP] * v;
        }
        for (int i = 0; i < 4; ++i) {
          a[i] *= inv;
          aa += a[i] * a[i];
          vstore8(a[i], 0, AT + (d0 + i) * RS + o);
          if (dY && d0 + i < D) fitc_store8(a[i], dY + (long)(d0 + i) * N, r0, N);
        }
      }
      const double8 wr = 0.5 * Dd * h * inv * inv + 0.5 * aa;
      const double8 gr = 0.5 * Dd * inv - wr;
      fitc_store8(gr, gvec, r0, N);
      sum_g += gr;
      // L_uu^T G_uf = D A^-1 v / lambda - 2 g v - (V alpha) alpha, four j at a time: four
      // independent sums over d (one alone waits on each add's latency) sharing each load of
      // alpha; each r_j still sums d in ascending order. V alpha is zero on rows M..MP.
      for (int j0 = 0; j0 < M; j0 += 4) {
        double8 r[4];
        for (int i = 0; i < 4; ++i) {
          const int j = j0 + i;  // < MP; rows past M are workspace padding, never stored
          r[i] = Dd * inv * vload8(0, HT + j * RS + o) - 2.0 * gr * vload8(0, VT + j * RS + o);
        }
        for (int d = 0; d < D; ++d) {
          const double8 a = vload8(0, AT + d * RS + o);
          __global const double* va = Valpha + j0 + (long)d * MP;
          r[0] -= va[0] * a;
          r[1] -= va[1] * a;
          r[2] -= va[2] * a;
          r[3] -= va[3] * a;
        }
        for (int i = 0; i < 4 && j0 + i < M; ++i) {
          vstore8(r[i], 0, RT + (j0 + i) * RS + o);
          vstore8(wr * vload8(0, VT + (j0 + i) * RS + o), 0, WT + (j0 + i) * RS + o);
        }
      }
    }
    fitc_matvec(M, MP, 2, LinvT, RT, GT, 0, 0.0);  // G_uf = L_uu^-T (...)
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
      const long r0 = step * RS + 8 * g, o = 8 * g;
      double8 dx[TCLVM_FITC_QMAX];
      for (int d = 0; d < TCLVM_FITC_QMAX; ++d) dx[d] = 0;
      for (int j = 0; j < M; ++j) {
        const double8 G = vload8(0, GT + j * RS + o), t = G * vload8(0, KT + j * RS + o);
        sum_G += G;
        sum_t += t;
#pragma unroll
        for (int d = 0; d < TCLVM_FITC_QMAX; ++d)
          if (d < q) {
            const double8 diff = vload8(0, XT + d * RS + o) - Z[j + (long)d * M], td = t * diff;
            dx[d] += td;
            dw8[d] += td * diff;
            dZ[j + (long)d * M] += w[d] * fitc_hsum8(td);
          }
      }
#pragma unroll
      for (int d = 0; d < TCLVM_FITC_QMAX; ++d)
        if (d < q) {
          __global double* col = dX + (long)d * N;
          fitc_store8(fitc_load8(col, r0, N) - w[d] * dx[d], col, r0, N);
        }
    }
    fitc_transpose(M, MP, WT, WR);
    fitc_rank_update(M, MP, 1, VT, WR, VwV);  // VwV += V (w V)^T
  }
  for (int d = 0; d < q; ++d) dw[d] = -0.5 * fitc_hsum8(dw8[d]);
  scal[0] = fitc_hsum8(sum_t);
  scal[1] = fitc_hsum8(sum_G);
  scal[2] = fitc_hsum8(sum_g);
}
