#include "covariance/stationary.h"

namespace tclvm::covariance {

void Stationary::do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  b.stationary_cross(profile_, X, Z, weights(), variance_, K);
}

void Stationary::do_diag(Backend& b, const DeviceMatrix&, DeviceMatrix& d) const { b.fill(variance_, d); }

void Stationary::do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const {
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(dim_);
  double dvar = 0, dalpha = 0;
  b.stationary_contract(profile_, X, Z, weights(), variance_, c.G, c.dX, c.dZ, &dw, &dvar, &dalpha);
  map_gradient(dw, dvar, dalpha, c.dparams);
}

void Stationary::do_diag_gradient(Backend& b, const DeviceMatrix&, Contraction c) const {
  // k(x, x) = variance f(0) = variance for every profile: no dependence on X, w or alpha.
  map_gradient(Eigen::VectorXd::Zero(dim_), sum_of_G(b, c), 0, c.dparams);
}

}  // namespace tclvm::covariance
