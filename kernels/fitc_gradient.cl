// The FITC gradient pass (likelihood/fitc_likelihood.cpp, stage 4) fused: a second pass over
// the data rows that recomputes K_uf and v_r = L_uu^-1 K_u,r for a step of rows and, with the
// combined factors A^-1, c and V alpha of the statistics, forms per row
//   alpha_r = (y_r - c^T v_r) / lambda_r,  h_r = v_r^T A^-1 v_r,
//   w_r = D/2 h_r / lambda_r^2 + |alpha_r|^2 / 2,  g_r = D / (2 lambda_r) - w_r,
//   G_uf(:, r) = L_uu^-T (D A^-1 v_r / lambda_r - 2 g_r v_r - (V alpha) alpha_r),
// then contracts G_uf with the squared-exponential block back to X (its rows: written), to Z
// and to the kernel's weights, variance and bias (partials), and accumulates
//   VwV = sum_r w_r v_r v_r^T  and  sum_r g_r.
// Y comes in the lanes layout, step by step (Ylanes: fitc_passes.cpp, do_set_outputs).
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
                                  __global const double* Ylanes, __global const double* gfac, __global double* dX,
                                  __global double* gvec, __global double* dY,
                                  __global double* work, const long wstride,
                                  __global double* partial, const long pstride) {
  const int p = get_global_id(0), P = get_global_size(0);
  __global const double* Linv = fac;
  __global const double* LinvT = fac + MP * MP;
  __global const double* s = fac + 2 * MP * MP;
  __global const double* w = s + MP;
  __global const double* Ainv = gfac;
  __global const double* mcT = gfac + MP * MP;      // -c^T (DP x MP)
  __global const double* mValpha = mcT + MP * DP;   // -V alpha (MP x DP)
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
    __global const double* Ystep = Ylanes + step * DP * RS;  // DP x ROWS, zero past D and N
    // The matrix products over the whole step (fitc_matvec: A read once per step), the
    // per-row work between them group by group.
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) fitc_cross8(g, step * RS + 8 * g, N, M, q, X, Z, w, variance, XT, KT);
    fitc_matvec(M, M, MP, 1, Linv, KT, VT, s, bias, 0);  // v = L_uu^-1 (K_rbf + bias 1)
    fitc_matvec(M, M, MP, 0, Ainv, VT, HT, 0, 0.0, 0);   // A^-1 v
    fitc_matvec(D, M, DP, 0, mcT, VT, AT, 0, 0.0, Ystep);  // y - c^T v (alpha before 1 / lambda)
    // |v|^2 and v^T A^-1 v of every group in one pass over j: the groups' sums are
    // independent chains (each still sums j in ascending order).
    double8 qd[TCLVM_FITC_GROUPS], h[TCLVM_FITC_GROUPS];
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) qd[g] = h[g] = 0;
    for (int j = 0; j < M; ++j)
#pragma unroll
      for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
        const double8 v = vload8(0, VT + j * RS + 8 * g);
        qd[g] += v * v;
        h[g] += v * vload8(0, HT + j * RS + 8 * g);
      }
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
      const long r0 = step * RS + 8 * g, o = 8 * g;
      const double8 mask = fitc_mask8(r0, N);
      const double8 lambda = select((double8)1.0, fitc_load8(dKff, r0, N) - qd[g] + inv_beta, mask > 0);
      const double8 inv = mask / lambda;  // 0 on padding rows: every term below vanishes there
      double8 aa = 0;
      for (int d = 0; d < D; ++d) {  // alpha_r = (y_r - c^T v_r) / lambda_r
        __global double* at = AT + d * RS + o;
        const double8 a = inv * vload8(0, at);
        aa += a * a;
        vstore8(a, 0, at);
        if (dY) fitc_store8(a, dY + (long)d * N, r0, N);
      }
      const double8 wr = 0.5 * Dd * h[g] * inv * inv + 0.5 * aa;
      const double8 gr = 0.5 * Dd * inv - wr;
      fitc_store8(gr, gvec, r0, N);
      sum_g += gr;
      for (int j = 0; j < M; ++j) {  // L_uu^T G_uf before its (V alpha) alpha part; w v
        const double8 v = vload8(0, VT + j * RS + o);
        vstore8(Dd * inv * vload8(0, HT + j * RS + o) - 2.0 * gr * v, 0, RT + j * RS + o);
        vstore8(wr * v, 0, WT + j * RS + o);
      }
    }
    // L_uu^T G_uf = D A^-1 v / lambda - 2 g v - (V alpha) alpha (V alpha zero on rows M..MP)
    fitc_matvec(M, D, MP, 0, mValpha, AT, RT, 0, 0.0, RT);
    fitc_matvec(M, M, MP, 2, LinvT, RT, GT, 0, 0.0, 0);  // G_uf = L_uu^-T (...)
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
