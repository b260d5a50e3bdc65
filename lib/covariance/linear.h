#pragma once
// Linear: k(x, x') = variance * x . x' (Bayesian linear regression on the inputs), through
// the backend's gemm; its square block is a syrk. Parameters: [log variance].
#include "covariance/single_variance.h"

namespace tclvm::covariance {

class Linear final : public SingleVariance {
 public:
  explicit Linear(Index input_dim, double variance = 1) : SingleVariance("linear", input_dim, variance) {}
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Linear>(*this); }

 protected:
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const override;  // syrk
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
};

}  // namespace tclvm::covariance
