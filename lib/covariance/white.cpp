#include "covariance/white.h"

namespace tclvm::covariance {

void White::do_cross(Backend& b, const DeviceMatrix&, const DeviceMatrix&, DeviceMatrix& K) const {
  b.fill(0, K);
}

void White::do_square(Backend& b, const DeviceMatrix&, DeviceMatrix& K) const {
  b.fill(0, K);
  b.add_diagonal(variance_, K);
}

// The cross block is identically zero: nothing depends on anything.
void White::do_cross_gradient(Backend&, const DeviceMatrix&, const DeviceMatrix&, Contraction) const {}

void White::do_square_gradient(Backend& b, const DeviceMatrix&, Contraction c) const {
  c.dparams[0] += variance_ * trace_of_G(b, c);
}

}  // namespace tclvm::covariance
