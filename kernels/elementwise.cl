// Element-wise kernels of OpenClBackend: one work-item per entry, 1-D launches rounded up to
// the work-group size (hence the bounds checks). Matrices are column-major doubles.
#pragma OPENCL EXTENSION cl_khr_fp64 : enable

__kernel void tclvm_fill(const long n, const double value, __global double* A) {
  const long k = get_global_id(0);
  if (k < n) A[k] = value;
}

// Y += alpha X
__kernel void tclvm_axpy(const long n, const double alpha, __global const double* X,
                         __global double* Y) {
  const long k = get_global_id(0);
  if (k < n) Y[k] += alpha * X[k];
}

__kernel void tclvm_scale(const long n, const double alpha, __global double* X) {
  const long k = get_global_id(0);
  if (k < n) X[k] *= alpha;
}

// B = A .* B
__kernel void tclvm_hadamard(const long n, __global const double* A, __global double* B) {
  const long k = get_global_id(0);
  if (k < n) B[k] *= A[k];
}

// A(:, j) *= v[j]
__kernel void tclvm_scale_columns(const long rows, const long cols, __global const double* v,
                                  __global double* A) {
  const long k = get_global_id(0);
  if (k < rows * cols) A[k] *= v[k / rows];
}

// A(i, :) *= v[i]
__kernel void tclvm_scale_rows(const long rows, const long cols, __global const double* v,
                               __global double* A) {
  const long k = get_global_id(0);
  if (k < rows * cols) A[k] *= v[k % rows];
}

// A(i, i) += alpha, A n x n
__kernel void tclvm_add_diagonal(const long n, const double alpha, __global double* A) {
  const long i = get_global_id(0);
  if (i < n) A[i + i * n] += alpha;
}

// C(i, j) = C(j, i) for i < j: CLBlast's syrk writes the lower triangle only.
// Global (n rounded up, n).
__kernel void tclvm_mirror_lower(const long n, __global double* C) {
  const long i = get_global_id(0), j = get_global_id(1);
  if (i < j && j < n) C[i + j * n] = C[j + i * n];
}
