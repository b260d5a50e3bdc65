#include "covariance/bias.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

Bias::Bias(Index input_dim, double variance) : dim_(input_dim) {
  if (input_dim < 1) throw Error("bias: input dimension must be >= 1, got " + std::to_string(input_dim));
  variance_ = require_positive("bias", "variance", variance);
}

Eigen::VectorXd Bias::params() const { return Eigen::VectorXd::Constant(1, std::log(variance_)); }

void Bias::set_params(const Eigen::VectorXd& p) {
  check_param_count("bias", p, 1);
  variance_ = positive_from_log("bias", "variance", p[0]);
}

void Bias::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  check_input(b, "bias.cross", "X", X, dim_);
  check_input(b, "bias.cross", "Z", Z, dim_);
  check_block("bias.cross", "K", K, X.rows(), Z.rows());
  b.fill(variance_, K);
}

void Bias::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  check_input(b, "bias.square", "X", X, dim_);
  check_block("bias.square", "K", K, X.rows(), X.rows());
  b.fill(variance_, K);
}

void Bias::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  check_input(b, "bias.diag", "X", X, dim_);
  check_block("bias.diag", "d", d, X.rows(), 1);
  b.fill(variance_, d);
}

void Bias::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                          const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                          Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "bias.cross_gradient";
  check_cross_gradient_args(b, who, X, Z, G, dX, dZ, dparams, dim_, 1);
  dparams[0] += variance_ * b.sum(G);
}

void Bias::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                           DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "bias.square_gradient";
  check_square_gradient_args(b, who, X, G, dX, dparams, dim_, 1);
  dparams[0] += variance_ * b.sum(G);
}

void Bias::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                         DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "bias.diag_gradient";
  check_diag_gradient_args(b, who, X, g, dX, dparams, dim_, 1);
  dparams[0] += variance_ * b.sum(g);
}

}  // namespace tclvm::covariance
