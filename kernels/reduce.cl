// Reductions of OpenClBackend. Each work-group reduces a strided share of the input in
// local memory and writes one partial sum; the host adds the (few) partials in a fixed
// order, so results are deterministic. The work-group size must be a power of two.
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

// Tree reduction of scratch[0..L) into scratch[0]; every work-item of the group calls it.
void tclvm_local_sum(__local double* scratch) {
  const int lid = get_local_id(0);
  for (int s = get_local_size(0) / 2; s > 0; s >>= 1) {
    barrier(CLK_LOCAL_MEM_FENCE);
    if (lid < s) scratch[lid] += scratch[lid + s];
  }
  barrier(CLK_LOCAL_MEM_FENCE);
}

// mode 0: sum of A[k * stride], k < count      (sum, trace with stride n + 1)
// mode 1: sum of A[k] * B[k]                    (dot)
// mode 2: number of k with A[k] NaN or infinite (all_finite)
// The sum is split into `groups` partials, partial[first + g] (several reductions share one
// buffer). Partial g is formed as a work-group of TCLVM_LANES work-items would form it:
// lane l sums A[k] for k = g LANES + l, then every step of groups * LANES, in ascending order;
// then the lanes' tree (lane l += lane l + s for s = LANES / 2, ..., 1; tclvm_local_sum's
// order). Here one work-item forms a whole partial in private memory, without barriers: the
// same additions in the same order (the same bits), and PoCL's barriers and work-groups cost
// it microseconds each. Partials g, g + (work-items), ... go to work-item g.
#ifndef TCLVM_LANES  // the host's OpenClBackend::kLanes, passed as a build option
#error "TCLVM_LANES must be defined by the host (-DTCLVM_LANES): the lanes' tree decides the bits"
#endif
__kernel void tclvm_reduce(const long count, const long stride, const int mode,
                           __global const double* A, __global const double* B,
                           __global double* partial, const long first, const int groups) {
  const long step = (long)groups * TCLVM_LANES;
  for (int g = get_global_id(0); g < groups; g += get_global_size(0)) {
    double acc[TCLVM_LANES];
    for (int l = 0; l < TCLVM_LANES; ++l) acc[l] = 0;
    for (long k0 = (long)g * TCLVM_LANES; k0 < count; k0 += step)
      for (int l = 0; l < TCLVM_LANES && k0 + l < count; ++l) {
        const long k = k0 + l;
        const double a = A[k * stride];
        if (mode == 0) acc[l] += a;
        else if (mode == 1) acc[l] += a * B[k];
        else acc[l] += isfinite(a) ? 0.0 : 1.0;
      }
    for (int s = TCLVM_LANES / 2; s > 0; s >>= 1)
      for (int l = 0; l < s; ++l) acc[l] += acc[l + s];
    partial[first + g] = acc[0];
  }
}

// out[j] = sum_i A(i, j) B(i, j): one work-group per column. Global (L, cols), local (L, 1).
__kernel void tclvm_column_dots(const long rows, __global const double* A,
                                __global const double* B, __global double* out,
                                __local double* scratch) {
  const long j = get_global_id(1);
  double acc = 0;
  for (long i = get_local_id(0); i < rows; i += get_local_size(0))
    acc += A[i + j * rows] * B[i + j * rows];
  scratch[get_local_id(0)] = acc;
  tclvm_local_sum(scratch);
  if (get_local_id(0) == 0) out[j] = scratch[0];
}
