#include "covariance/white.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

White::White(Index input_dim, double variance) : dim_(input_dim) {
  if (input_dim < 1) throw Error("white: input dimension must be >= 1, got " + std::to_string(input_dim));
  variance_ = require_positive("white", "variance", variance);
}

Eigen::VectorXd White::params() const { return Eigen::VectorXd::Constant(1, std::log(variance_)); }

void White::set_params(const Eigen::VectorXd& p) {
  check_param_count("white", p, 1);
  variance_ = positive_from_log("white", "variance", p[0]);
}

void White::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  check_input(b, "white.cross", "X", X, dim_);
  check_input(b, "white.cross", "Z", Z, dim_);
  check_block("white.cross", "K", K, X.rows(), Z.rows());
  b.fill(0, K);
}

void White::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  check_input(b, "white.square", "X", X, dim_);
  check_block("white.square", "K", K, X.rows(), X.rows());
  b.fill(0, K);
  b.add_diagonal(variance_, K);
}

void White::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  check_input(b, "white.diag", "X", X, dim_);
  check_block("white.diag", "d", d, X.rows(), 1);
  b.fill(variance_, d);
}

void White::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                           const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                           Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "white.cross_gradient";
  check_cross_gradient_args(b, who, X, Z, G, dX, dZ, dparams, dim_, 1);
  // The cross block is identically zero: nothing depends on anything.
}

void White::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                            DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "white.square_gradient";
  check_square_gradient_args(b, who, X, G, dX, dparams, dim_, 1);
  dparams[0] += variance_ * b.trace(G);
}

void White::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                          DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const char* who = "white.diag_gradient";
  check_diag_gradient_args(b, who, X, g, dX, dparams, dim_, 1);
  dparams[0] += variance_ * b.sum(g);
}

}  // namespace tclvm::covariance
