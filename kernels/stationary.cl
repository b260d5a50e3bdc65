// The stationary profiles' blocks and gradient contractions (kernels/profile.cl gives f):
//   K(i, j) = variance * f(r2(i, j)),  r2(i, j) = sum_d w[d] (X(i, d) - Z(j, d))^2
// The squared exponential has its own fused, vectorised kernels (sqexp.cl); these are the
// plain ones for the other profiles: one work-item per output entry, X (n x q), Z (m x q),
// K, G and T (n x m), column-major.
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

inline double tclvm_r2(const long i, const long j, const long n, const long m, const int q,
                       __global const double* X, __global const double* Z, __constant double* w) {
  double r2 = 0;
  for (int d = 0; d < q; ++d) {
    const double diff = X[i + d * n] - Z[j + d * m];
    r2 += w[d] * diff * diff;
  }
  return r2;
}

// Global (n, m).
__kernel void tclvm_profile_cross(const long n, const long m, const int q, __global const double* X,
                                  __global const double* Z, __constant double* w, const double variance,
                                  const int kind, const double alpha, __global double* K) {
  const long i = get_global_id(0), j = get_global_id(1);
  if (i >= n) return;
  double f, df, dfa;
  tclvm_profile(kind, alpha, tclvm_r2(i, j, n, m, q, X, Z, w), &f, &df, &dfa);
  K[i + j * n] = variance * f;
}

// Global (n, m): T = G .* dK/dr2, GF = G .* f, GA = G .* dK/dalpha.
__kernel void tclvm_profile_slope(const long n, const long m, const int q, __global const double* X,
                                  __global const double* Z, __constant double* w, const double variance,
                                  const int kind, const double alpha, __global const double* G,
                                  __global double* T, __global double* GF, __global double* GA) {
  const long i = get_global_id(0), j = get_global_id(1);
  if (i >= n) return;
  double f, df, dfa;
  tclvm_profile(kind, alpha, tclvm_r2(i, j, n, m, q, X, Z, w), &f, &df, &dfa);
  const long k = i + j * n;
  T[k] = G[k] * variance * df;
  GF[k] = G[k] * f;
  GA[k] = G[k] * variance * dfa;
}

// Global (n, q): P(i, d) = sum_j T(i, j) (X(i, d) - Z(j, d)).
__kernel void tclvm_profile_rows(const long n, const long m, __global const double* X,
                                 __global const double* Z, __global const double* T, __global double* P) {
  const long i = get_global_id(0), d = get_global_id(1);
  if (i >= n) return;
  const double x = X[i + d * n];
  double s = 0;
  for (long j = 0; j < m; ++j) s += T[i + j * n] * (x - Z[j + d * m]);
  P[i + d * n] = s;
}

// Global (m, q): P1(j, d) = sum_i T(i, j) (X(i, d) - Z(j, d)), P2(j, d) the same of diff^2.
__kernel void tclvm_profile_columns(const long n, const long m, __global const double* X,
                                    __global const double* Z, __global const double* T,
                                    __global double* P1, __global double* P2) {
  const long j = get_global_id(0), d = get_global_id(1);
  if (j >= m) return;
  const double z = Z[j + d * m];
  double s1 = 0, s2 = 0;
  for (long i = 0; i < n; ++i) {
    const double t = T[i + j * n], diff = X[i + d * n] - z;
    s1 += t * diff;
    s2 += t * diff * diff;
  }
  P1[j + d * m] = s1;
  P2[j + d * m] = s2;
}
