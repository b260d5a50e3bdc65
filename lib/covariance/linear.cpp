#include "covariance/linear.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {
using compute::Transpose;

Linear::Linear(Index input_dim, double variance) : dim_(input_dim) {
  if (input_dim < 1) throw Error("linear: input dimension must be >= 1, got " + std::to_string(input_dim));
  variance_ = require_positive("linear", "variance", variance);
}

Eigen::VectorXd Linear::params() const { return Eigen::VectorXd::Constant(1, std::log(variance_)); }

void Linear::set_params(const Eigen::VectorXd& p) {
  check_param_count("linear", p, 1);
  variance_ = positive_from_log("linear", "variance", p[0]);
}

void Linear::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  check_input(b, "linear.cross", "X", X, dim_);
  check_input(b, "linear.cross", "Z", Z, dim_);
  check_block("linear.cross", "K", K, X.rows(), Z.rows());
  b.gemm(Transpose::No, Transpose::Yes, variance_, X, Z, 0, K);
}

void Linear::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  check_input(b, "linear.square", "X", X, dim_);
  check_block("linear.square", "K", K, X.rows(), X.rows());
  b.syrk(Transpose::No, variance_, X, 0, K);
}

void Linear::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  check_input(b, "linear.diag", "X", X, dim_);
  check_block("linear.diag", "d", d, X.rows(), 1);
  // d_i = variance |x_i|^2 = variance (X .* X) 1
  DeviceMatrix sq = b.allocate(X.rows(), X.cols());
  b.copy(X, sq);
  b.hadamard(X, sq);
  DeviceMatrix ones = b.allocate(X.cols(), 1);
  b.fill(1, ones);
  b.gemv(Transpose::No, variance_, sq, ones, 0, d);
}

void Linear::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                            const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                            Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "linear.cross_gradient";
  check_cross_gradient_args(b, who, X, Z, G, dX, dZ, dparams, dim_, 1);
  // G Z (n x q) serves both dX = variance G Z and dL/dvariance = sum(X .* G Z).
  DeviceMatrix GZ = b.allocate(X.rows(), dim_);
  b.gemm(Transpose::No, Transpose::No, 1, G, Z, 0, GZ);
  dparams[0] += variance_ * b.dot(X, GZ);
  if (dX) b.axpy(variance_, GZ, *dX);
  if (dZ) b.gemm(Transpose::Yes, Transpose::No, variance_, G, X, 1, *dZ);
}

void Linear::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                             DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "linear.square_gradient";
  check_square_gradient_args(b, who, X, G, dX, dparams, dim_, 1);
  DeviceMatrix GX = b.allocate(X.rows(), dim_);
  b.gemm(Transpose::No, Transpose::No, 1, G, X, 0, GX);
  dparams[0] += variance_ * b.dot(X, GX);
  if (dX) {  // d/dX sum G .* (v X X^T) = v (G + G^T) X
    b.axpy(variance_, GX, *dX);
    b.gemm(Transpose::Yes, Transpose::No, variance_, G, X, 1, *dX);
  }
}

void Linear::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                           DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "linear.diag_gradient";
  check_diag_gradient_args(b, who, X, g, dX, dparams, dim_, 1);
  // gX = diag(g) X: dX += 2 variance gX, dL/dvariance = sum(X .* gX).
  DeviceMatrix gX = b.allocate(X.rows(), dim_);
  b.copy(X, gX);
  b.scale_rows(g, gX);
  dparams[0] += variance_ * b.dot(X, gX);
  if (dX) b.axpy(2 * variance_, gX, *dX);
}

}  // namespace tclvm::covariance
