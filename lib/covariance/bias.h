#pragma once
// Bias: k(x, x') = variance for every pair (a constant offset with prior variance `variance`).
// Its square block is its cross block. Parameters: [log variance].
#include "covariance/single_variance.h"

namespace tclvm::covariance {

class Bias final : public SingleVariance {
 public:
  explicit Bias(Index input_dim, double variance = 1) : SingleVariance("bias", input_dim, variance) {}
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Bias>(*this); }
  Reductions square_gradient_reductions() const override { return {true, false}; }  // sum(G)

 protected:
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
};

}  // namespace tclvm::covariance
