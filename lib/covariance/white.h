#pragma once
// White noise, GPmat's convention: K(X, X) = variance * I, diag = variance, and the cross
// block K(X, Z) = 0 identically (even when X and Z hold the same points), so white is the
// kernel whose square block is not its cross block. Parameters: [log variance].
#include "covariance/single_variance.h"

namespace tclvm::covariance {

class White final : public SingleVariance {
 public:
  explicit White(Index input_dim, double variance = 1) : SingleVariance("white", input_dim, variance) {}
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<White>(*this); }
  Reductions square_gradient_reductions() const override { return {false, true}; }  // trace(G)

 protected:
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
  void do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
};

}  // namespace tclvm::covariance
