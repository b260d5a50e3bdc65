#include "covariance/squared_exponential.h"

#include "covariance/checks.h"

namespace tclvm::covariance {

void SquaredExponential::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                               DeviceMatrix& K) const {
  const std::string who = name() + ".cross";
  check_input(b, who, "X", X, dim_);
  check_input(b, who, "Z", Z, dim_);
  check_block(who, "K", K, X.rows(), Z.rows());
  b.sqexp_cross(X, Z, weights(), variance_, K);
}

void SquaredExponential::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  const std::string who = name() + ".square";
  check_input(b, who, "X", X, dim_);
  check_block(who, "K", K, X.rows(), X.rows());
  b.sqexp_cross(X, X, weights(), variance_, K);
}

void SquaredExponential::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  const std::string who = name() + ".diag";
  check_input(b, who, "X", X, dim_);
  check_block(who, "d", d, X.rows(), 1);
  b.fill(variance_, d);
}

void SquaredExponential::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                                        const DeviceMatrix& G, DeviceMatrix* dX,
                                        DeviceMatrix* dZ,
                                        Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".cross_gradient";
  check_cross_gradient_args(b, who, X, Z, G, dX, dZ, dparams, dim_, num_params());
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(dim_);
  double dvar = 0;
  b.sqexp_contract(X, Z, weights(), variance_, G, dX, dZ, &dw, &dvar);
  map_gradient(dw, dvar, dparams);
}

void SquaredExponential::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                                         DeviceMatrix* dX,
                                         Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".square_gradient";
  check_square_gradient_args(b, who, X, G, dX, dparams, dim_, num_params());
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(dim_);
  double dvar = 0;
  // X is both arguments: its gradient is the sum of the first- and second-argument terms.
  b.sqexp_contract(X, X, weights(), variance_, G, dX, dX, &dw, &dvar);
  map_gradient(dw, dvar, dparams);
}

void SquaredExponential::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                                       DeviceMatrix* dX,
                                       Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".diag_gradient";
  check_diag_gradient_args(b, who, X, g, dX, dparams, dim_, num_params());
  // k(x, x) = variance: no dependence on X or on w.
  map_gradient(Eigen::VectorXd::Zero(dim_), b.sum(g), dparams);
}

}  // namespace tclvm::covariance
