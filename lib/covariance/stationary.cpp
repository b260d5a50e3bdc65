#include "covariance/stationary.h"

#include "covariance/checks.h"

namespace tclvm::covariance {

void Stationary::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                               DeviceMatrix& K) const {
  const std::string who = name() + ".cross";
  check_input(b, who, "X", X, dim_);
  check_input(b, who, "Z", Z, dim_);
  check_block(who, "K", K, X.rows(), Z.rows());
  b.stationary_cross(profile_, X, Z, weights(), variance_, K);
}

void Stationary::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  const std::string who = name() + ".square";
  check_input(b, who, "X", X, dim_);
  check_block(who, "K", K, X.rows(), X.rows());
  b.stationary_cross(profile_, X, X, weights(), variance_, K);
}

void Stationary::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  const std::string who = name() + ".diag";
  check_input(b, who, "X", X, dim_);
  check_block(who, "d", d, X.rows(), 1);
  b.fill(variance_, d);
}

void Stationary::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                                        const DeviceMatrix& G, DeviceMatrix* dX,
                                        DeviceMatrix* dZ,
                                        Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".cross_gradient";
  check_cross_gradient_args(b, who, X, Z, G, dX, dZ, dparams, dim_, num_params());
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(dim_);
  double dvar = 0, dalpha = 0;
  b.stationary_contract(profile_, X, Z, weights(), variance_, G, dX, dZ, &dw, &dvar, &dalpha);
  map_gradient(dw, dvar, dalpha, dparams);
}

void Stationary::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                                         DeviceMatrix* dX,
                                         Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".square_gradient";
  check_square_gradient_args(b, who, X, G, dX, dparams, dim_, num_params());
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(dim_);
  double dvar = 0, dalpha = 0;
  // X is both arguments: its gradient is the sum of the first- and second-argument terms.
  b.stationary_contract(profile_, X, X, weights(), variance_, G, dX, dX, &dw, &dvar, &dalpha);
  map_gradient(dw, dvar, dalpha, dparams);
}

void Stationary::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                                       DeviceMatrix* dX,
                                       Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".diag_gradient";
  check_diag_gradient_args(b, who, X, g, dX, dparams, dim_, num_params());
  // k(x, x) = variance f(0) = variance for every profile: no dependence on X, w or alpha.
  map_gradient(Eigen::VectorXd::Zero(dim_), b.sum(g), 0, dparams);
}

}  // namespace tclvm::covariance
