#pragma once
// Which covariances the fused FITC passes (compute/fitc_passes.h) take, and how their raw
// contractions map back to the covariance's parameters. The passes compute the cross block
// as one squared exponential plus a constant, so the kernel must be rbf or rbfard, alone or
// in a sum with bias and white parts (white has no cross block); anything else runs the
// likelihood's unfused stages. The parameter maps follow rbf.h, rbf_ard.h and bias.h, and
// the fused-versus-unfused agreement test pins them.
#include <optional>
#include <vector>

#include "compute/fitc_passes.h"
#include "covariance/covariance.h"

namespace tclvm::likelihood {

class FusedFitcKernel {
 public:
  // The cross form of k, or nothing when the passes cannot compute k's cross block.
  static std::optional<FusedFitcKernel> of(const covariance::Covariance& k);
  const compute::FitcCrossForm& form() const { return form_; }
  // dparams += the cross block's part of dL/dparams, from the gradient pass's contractions.
  void add_gradient(const compute::FitcPassGradient& r, Eigen::Ref<Eigen::VectorXd> dparams) const;

 private:
  compute::FitcCrossForm form_;
  Eigen::Index rbf_offset_ = -1;
  bool ard_ = false;
  std::vector<std::pair<Eigen::Index, double>> biases_;  // (offset, variance) of each bias part
};

}  // namespace tclvm::likelihood
