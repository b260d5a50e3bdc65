// The FITC statistics pass (likelihood/fitc_factors.h, FitcStatistics) fused: one pass over
// the data rows that recomputes K_uf for a step of rows and accumulates the sums over rows
//   VLV = sum_r v_r v_r^T / lambda_r,  VLY = sum_r v_r y_r^T / lambda_r,
//   yLy = sum_r |y_r|^2 / lambda_r,    log det Lambda = sum_r log lambda_r,
// with v_r = L_uu^-1 K_u,r and lambda_r = diag K_ff(r) - |v_r|^2 + 1/beta, without any N x M
// matrix. (Shared helpers and the layouts: fitc_common.cl.)
//
// Launch geometry: a 1-D range of P work-items (any local size); work-item p takes the steps
// p, p + P, p + 2P, ... of TCLVM_FITC_ROWS rows and accumulates its own partial
//   partial + p * pstride: VLV (M x MP, row-major, upper blocks only) | VLY (M x DP) |
//                          yLy | log det | (smallest lambda, its row)
// which tclvm_fitc_sum_partials then adds (and takes the smallest lambda of). Workspace
// per work-item: wstride doubles at work + p * wstride.
__kernel void tclvm_fitc_statistics(const long N, const int M, const int MP, const int D, const int DP,
                                    const int q, __global const double* X, __global const double* Z,
                                    __global const double* fac, const double variance, const double bias,
                                    __global const double* dKff, const double inv_beta,
                                    __global const double* Yrows, __global const double* yy,
                                    __global double* work, const long wstride,
                                    __global double* partial, const long pstride) {
  const int p = get_global_id(0), P = get_global_size(0);
  __global const double* Linv = fac;
  __global const double* s = fac + 2 * MP * MP;
  __global const double* w = s + MP;
  __global double* XT = work + p * wstride;                     // q x ROWS
  __global double* KT = XT + TCLVM_FITC_QMAX * TCLVM_FITC_ROWS;  // MP x ROWS: K_uf (sq.-exp. part)
  __global double* VT = KT + MP * TCLVM_FITC_ROWS;               // MP x ROWS: v
  __global double* UT = VT + MP * TCLVM_FITC_ROWS;               // MP x ROWS: v / lambda
  __global double* UR = UT + MP * TCLVM_FITC_ROWS;               // ROWS x MP: the same, row-major
  __global double* VLV = partial + p * pstride;
  __global double* VLY = VLV + (long)M * MP;
  __global double* scal = VLY + (long)M * DP;
  for (long e = 0; e < (long)M * (MP + DP); ++e) VLV[e] = 0;
  double8 yLy = 0, logdet = 0;
  double min_lambda = INFINITY, min_row = -1;
  const long steps = (N + TCLVM_FITC_ROWS - 1) / TCLVM_FITC_ROWS;
  for (long step = p; step < steps; step += P) {
    const long rs = step * TCLVM_FITC_ROWS;
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) fitc_cross8(g, rs + 8 * g, N, M, q, X, Z, w, variance, XT, KT);
    fitc_matvec(M, M, MP, 1, Linv, KT, VT, s, bias, 0);  // v = L_uu^-1 (K_rbf + bias 1)
    // |v|^2 of every group in one pass over j: the groups' sums are independent chains (each
    // still sums j in ascending order).
    double8 qd[TCLVM_FITC_GROUPS];
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) qd[g] = 0;
    for (int j = 0; j < M; ++j)
#pragma unroll
      for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
        const double8 v = vload8(0, VT + j * TCLVM_FITC_ROWS + 8 * g);
        qd[g] += v * v;
      }
    for (int g = 0; g < TCLVM_FITC_GROUPS; ++g) {
      const long r0 = rs + 8 * g;
      const double8 mask = fitc_mask8(r0, N);
      const double8 lambda = select((double8)1.0, fitc_load8(dKff, r0, N) - qd[g] + inv_beta, mask > 0);
      double lam[8];
      vstore8(lambda, 0, lam);
      for (int i = 0; i < 8; ++i)
        if (!isnan(min_lambda) && (isnan(lam[i]) || lam[i] < min_lambda)) {  // the first NaN stays
          min_lambda = lam[i];
          min_row = r0 + i;
        }
      const double8 inv = mask / lambda;
      yLy += inv * fitc_load8(yy, r0, N);
      logdet += mask * log(lambda);
      for (int j = 0; j < M; ++j) {
        __global double* u = UT + j * TCLVM_FITC_ROWS + 8 * g;
        vstore8(inv * vload8(0, VT + j * TCLVM_FITC_ROWS + 8 * g), 0, u);
      }
    }
    fitc_transpose(M, MP, UT, UR);
    fitc_rank_update(M, MP, 1, VT, UR, VLV);                     // VLV += V U^T
    fitc_rank_update(M, DP, 0, UT, Yrows + rs * DP, VLY);        // VLY += U Y
  }
  scal[0] = fitc_hsum8(yLy);
  scal[1] = fitc_hsum8(logdet);
  scal[2] = min_lambda;
  scal[3] = min_row;
}
