// The squared-exponential family's fused kernels: the cross block and its gradient
// contractions, recomputing K(i, j) on the fly so that nothing n x m x q is ever stored.
//   K(i, j) = variance * exp(-0.5 sum_d w[d] (X(i, d) - Z(j, d))^2)
// X is n x q, Z is m x q, K and G are n x m, all column-major.
//
// Each work-item handles 8 consecutive rows i as one double8 (the contiguous index of X,
// K and G). PoCL does not vectorise a work-item loop that contains a loop of its own (the
// loops over d and j here), so the kernels are vectorised by hand; the last, partial group
// of 8 rows takes the scalar path.
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

#ifndef TCLVM_QCHUNK
#define TCLVM_QCHUNK 4  // input dimensions accumulated per launch of the contractions
#endif

// Loops over the dimensions of a chunk have a compile-time bound and a guard, so that
// after unrolling the private accumulator arrays are indexed by constants and live in
// registers (a runtime-bounded loop would put them in memory).
#define TCLVM_FOR_CHUNK(c) \
  _Pragma("unroll") for (int c = 0; c < TCLVM_QCHUNK; ++c) if (c < dc)

inline double tclvm_sqexp(const long i, const long j, const long n, const long m, const int q,
                          __global const double* X, __global const double* Z,
                          __constant double* w, const double variance) {
  double r2 = 0;
  for (int d = 0; d < q; ++d) {
    const double diff = X[i + d * n] - Z[j + d * m];
    r2 += w[d] * diff * diff;
  }
  return variance * exp(-0.5 * r2);
}

inline double8 tclvm_sqexp8(const long i0, const long j, const long n, const long m, const int q,
                            __global const double* X, __global const double* Z,
                            __constant double* w, const double variance) {
  double8 r2 = 0;
  for (int d = 0; d < q; ++d) {
    const double8 diff = vload8(0, X + i0 + d * n) - Z[j + d * m];
    r2 += w[d] * diff * diff;
  }
  return variance * exp(-0.5 * r2);
}

inline double tclvm_hsum8(const double8 v) {
  const double4 a = v.lo + v.hi;
  const double2 b = a.lo + a.hi;
  return b.x + b.y;
}

// Global (ceil(n / 8) rounded up to the work-group size, m).
__kernel void tclvm_sqexp_cross(const long n, const long m, const int q,
                                __global const double* X, __global const double* Z,
                                __constant double* w, const double variance,
                                __global double* K) {
  const long i0 = get_global_id(0) * 8, j = get_global_id(1);
  if (i0 >= n) return;
  if (i0 + 8 <= n) {
    vstore8(tclvm_sqexp8(i0, j, n, m, q, X, Z, w, variance), 0, K + i0 + j * n);
  } else {
    for (long i = i0; i < n; ++i) K[i + j * n] = tclvm_sqexp(i, j, n, m, q, X, Z, w, variance);
  }
}

// dX(i, d) -= w[d] sum_j G(i, j) K(i, j) (X(i, d) - Z(j, d)) for d in [d0, d0 + dc).
// One work-item per 8 rows (global ceil(n / 8) rounded up): the sum over j is private.
__kernel void tclvm_sqexp_contract_dx(const long n, const long m, const int q, const int d0,
                                      const int dc, __global const double* X,
                                      __global const double* Z, __constant double* w,
                                      const double variance, __global const double* G,
                                      __global double* dX) {
  const long i0 = get_global_id(0) * 8;
  if (i0 >= n) return;
  if (i0 + 8 <= n) {
    double8 acc[TCLVM_QCHUNK], x[TCLVM_QCHUNK];
    TCLVM_FOR_CHUNK(c) {
      acc[c] = 0;
      x[c] = vload8(0, X + i0 + (d0 + c) * n);
    }
    for (long j = 0; j < m; ++j) {
      const double8 t = vload8(0, G + i0 + j * n) * tclvm_sqexp8(i0, j, n, m, q, X, Z, w, variance);
      TCLVM_FOR_CHUNK(c) acc[c] += t * (x[c] - Z[j + (d0 + c) * m]);
    }
    TCLVM_FOR_CHUNK(c) {
      __global double* out = dX + i0 + (d0 + c) * n;
      vstore8(vload8(0, out) - w[d0 + c] * acc[c], 0, out);
    }
  } else {
    for (long i = i0; i < n; ++i) {
      double acc[TCLVM_QCHUNK];
      TCLVM_FOR_CHUNK(c) acc[c] = 0;
      for (long j = 0; j < m; ++j) {
        const double t = G[i + j * n] * tclvm_sqexp(i, j, n, m, q, X, Z, w, variance);
        TCLVM_FOR_CHUNK(c) acc[c] += t * (X[i + (d0 + c) * n] - Z[j + (d0 + c) * m]);
      }
      TCLVM_FOR_CHUNK(c) dX[i + (d0 + c) * n] -= w[d0 + c] * acc[c];
    }
  }
}

// Partial sums over i for the Z, w and variance gradients, for d in [d0, d0 + dc):
//   partial[((c)      * m + j) * B + b] = sum_i t (X(i,d) - Z(j,d))     (dZ, c < dc)
//   partial[((dc + c) * m + j) * B + b] = sum_i t (X(i,d) - Z(j,d))^2   (dw)
//   partial[((2 dc)   * m + j) * B + b] = sum_i t                       (dvariance)
// with t = G(i, j) K(i, j). Partial (b, j) is formed as a work-group of L = TCLVM_LANES
// lanes would form it: lane l visits the 8-row groups b L + l + k B L in ascending k (a
// double8 sum, its horizontal sum, plus the scalar tail), then the lanes' tree (lane l +=
// lane l + s for s = L / 2, ..., 1). One work-item forms a whole partial, without barriers:
// the same additions in the same order as the work-group of L it replaced (the same bits),
// and PoCL spends microseconds on each barrier and work-group. Global (B, m rounded up),
// any local size; work-items past m do nothing.
#ifndef TCLVM_LANES  // the host's OpenClBackend::kLanes, passed as a build option
#error "TCLVM_LANES must be defined by the host (-DTCLVM_LANES): the lanes' tree decides the bits"
#endif
__kernel void tclvm_sqexp_contract_partial(const long n, const long m, const int q,
                                           const int d0, const int dc,
                                           __global const double* X, __global const double* Z,
                                           __constant double* w, const double variance,
                                           __global const double* G, __global double* partial) {
  const long b = get_global_id(0), B = get_global_size(0), j = get_global_id(1);
  if (j >= m) return;
  const int L = TCLVM_LANES, nv = 2 * dc + 1;
  double zj[TCLVM_QCHUNK];
  TCLVM_FOR_CHUNK(c) zj[c] = Z[j + (d0 + c) * m];
  double lane[(2 * TCLVM_QCHUNK + 1) * TCLVM_LANES];  // value v of lane l at v L + l
  for (int lid = 0; lid < L; ++lid) {
    if ((b * L + lid) * 8 >= n) {  // a lane without rows holds exact zeros (the tree adds them)
      for (int v = 0; v < nv; ++v) lane[v * L + lid] = 0;
      continue;
    }
    double8 az[TCLVM_QCHUNK], aw[TCLVM_QCHUNK], av = 0;
    double sz[TCLVM_QCHUNK], sw[TCLVM_QCHUNK], sv = 0;  // the scalar tail
    TCLVM_FOR_CHUNK(c) {
      az[c] = aw[c] = 0;
      sz[c] = sw[c] = 0;
    }
    for (long i0 = (b * L + lid) * 8; i0 < n; i0 += B * L * 8) {
      if (i0 + 8 <= n) {
        const double8 t = vload8(0, G + i0 + j * n) * tclvm_sqexp8(i0, j, n, m, q, X, Z, w, variance);
        av += t;
        TCLVM_FOR_CHUNK(c) {
          const double8 diff = vload8(0, X + i0 + (d0 + c) * n) - zj[c];
          az[c] += t * diff;
          aw[c] += t * diff * diff;
        }
      } else {
        for (long i = i0; i < n; ++i) {
          const double t = G[i + j * n] * tclvm_sqexp(i, j, n, m, q, X, Z, w, variance);
          sv += t;
          TCLVM_FOR_CHUNK(c) {
            const double diff = X[i + (d0 + c) * n] - zj[c];
            sz[c] += t * diff;
            sw[c] += t * diff * diff;
          }
        }
      }
    }
    TCLVM_FOR_CHUNK(c) {
      lane[c * L + lid] = tclvm_hsum8(az[c]) + sz[c];
      lane[(dc + c) * L + lid] = tclvm_hsum8(aw[c]) + sw[c];
    }
    lane[2 * dc * L + lid] = tclvm_hsum8(av) + sv;
  }
  for (int s = L / 2; s > 0; s >>= 1)
    for (int l = 0; l < s; ++l)
      for (int v = 0; v < nv; ++v) lane[v * L + l] += lane[v * L + l + s];
  for (int v = 0; v < nv; ++v) partial[(v * m + j) * B + b] = lane[v * L];
}

// dZ(j, d0 + c) += w[d0 + c] sum_b partial[(c m + j) B + b]. Global (m rounded up, dc).
__kernel void tclvm_sqexp_contract_dz(const long m, const long B, const int d0,
                                      __global const double* partial, __constant double* w,
                                      __global double* dZ) {
  const long j = get_global_id(0);
  const int c = get_global_id(1);
  if (j >= m) return;
  double s = 0;
  for (long b = 0; b < B; ++b) s += partial[(c * m + j) * B + b];
  dZ[j + (d0 + c) * m] += w[d0 + c] * s;
}
