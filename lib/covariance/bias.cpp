#include "covariance/bias.h"

namespace tclvm::covariance {

void Bias::do_cross(Backend& b, const DeviceMatrix&, const DeviceMatrix&, DeviceMatrix& K) const {
  b.fill(variance_, K);
}

// Nothing depends on the inputs: only the variance has a gradient, variance * sum(G).
void Bias::do_cross_gradient(Backend& b, const DeviceMatrix&, const DeviceMatrix&, Contraction c) const {
  c.dparams[0] += variance_ * sum_of_G(b, c);
}

}  // namespace tclvm::covariance
