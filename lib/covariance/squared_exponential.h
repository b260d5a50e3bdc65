#pragma once
// The machinery the RBF family shares: k(x, x') = variance * exp(-0.5 sum_d w_d (x_d - x'_d)^2)
// on the backend's fused sqexp_cross / sqexp_contract. A subclass says how its parameters
// give the per-dimension weights w and maps dL/dw, dL/dvariance back to its parameters.
#include "covariance/covariance.h"

namespace tclvm::covariance {

class SquaredExponential : public Covariance {
 public:
  Index input_dim() const override { return dim_; }

  void cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
             DeviceMatrix& K) const override;
  void square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const override;
  void diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                      const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                      Eigen::Ref<Eigen::VectorXd> dparams) const override;
  void square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                       DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const override;
  void diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g, DeviceMatrix* dX,
                     Eigen::Ref<Eigen::VectorXd> dparams) const override;

  double variance() const { return variance_; }

 protected:
  explicit SquaredExponential(Index dim) : dim_(dim) {}
  // w (size input_dim), from the current parameters.
  virtual Eigen::VectorXd weights() const = 0;
  // dparams += d params of (dL/dw, dL/dvariance).
  virtual void map_gradient(const Eigen::VectorXd& dw, double dvariance,
                            Eigen::Ref<Eigen::VectorXd> dparams) const = 0;

  Index dim_;
  double variance_ = 1;
};

}  // namespace tclvm::covariance
