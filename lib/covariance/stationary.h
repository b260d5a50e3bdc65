#pragma once
// The machinery the stationary covariances share: k(x, x') = variance * f(sum_d w_d (x_d - x'_d)^2)
// for a profile f of the backend (compute/profile.h: squared exponential, Matern 3/2 and 5/2,
// rational quadratic) on Backend::stationary_cross / stationary_contract. A subclass says
// how its parameters give the per-dimension weights w and maps dL/dw, dL/dvariance and
// dL/dalpha (the profile's shape, when it has one) back to its parameters.
#include "covariance/covariance.h"

namespace tclvm::covariance {

class Stationary : public Covariance {
 public:
  Index input_dim() const override { return dim_; }
  double variance() const { return variance_; }

 protected:
  explicit Stationary(Index dim, compute::Profile profile = {}) : dim_(dim), profile_(profile) {}
  // The square block and its gradient are the cross ones with X in both arguments (the
  // defaults): X's gradient is then the sum of the first- and second-argument terms.
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
  // w (size input_dim), from the current parameters.
  virtual Eigen::VectorXd weights() const = 0;
  // dparams += d params of (dL/dw, dL/dvariance, dL/dalpha).
  virtual void map_gradient(const Eigen::VectorXd& dw, double dvariance, double dalpha,
                            Eigen::Ref<Eigen::VectorXd> dparams) const = 0;

  Index dim_;
  compute::Profile profile_;
  double variance_ = 1;
};

}  // namespace tclvm::covariance
