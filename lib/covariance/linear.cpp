#include "covariance/linear.h"

#include "covariance/checks.h"

namespace tclvm::covariance {
using compute::Transpose;

void Linear::do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  b.gemm(Transpose::No, Transpose::Yes, variance_, X, Z, 0, K);
}

void Linear::do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  b.syrk(Transpose::No, variance_, X, 0, K);
}

void Linear::do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const { scaled_row_norms(b, X, variance_, d); }

// The square block's gradient is this one with Z = X and dZ = dX: d/dX sum G .* (v X X^T)
// = v (G + G^T) X.
void Linear::do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const {
  // G Z (n x q) serves both dX = variance G Z and dL/dvariance = sum(X .* G Z).
  DeviceMatrix GZ = b.allocate(X.rows(), dim_);
  b.gemm(Transpose::No, Transpose::No, 1, c.G, Z, 0, GZ);
  c.dparams[0] += variance_ * b.dot(X, GZ);
  if (c.dX) b.axpy(variance_, GZ, *c.dX);
  if (c.dZ) b.gemm(Transpose::Yes, Transpose::No, variance_, c.G, X, 1, *c.dZ);
}

void Linear::do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  // gX = diag(g) X: dX += 2 variance gX, dL/dvariance = sum(X .* gX).
  DeviceMatrix gX = b.allocate(X.rows(), dim_);
  b.copy(X, gX);
  b.scale_rows(c.G, gX);
  c.dparams[0] += variance_ * b.dot(X, gX);
  if (c.dX) b.axpy(2 * variance_, gX, *c.dX);
}

}  // namespace tclvm::covariance
