#pragma once
// Linear: k(x, x') = variance * x . x' (Bayesian linear regression on the inputs), through
// the backend's gemm/syrk.
// Parameters: [log variance].
#include "covariance/covariance.h"

namespace tclvm::covariance {

class Linear final : public Covariance {
 public:
  explicit Linear(Index input_dim, double variance = 1);
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Linear>(*this); }
  std::string name() const override { return "linear"; }
  Index input_dim() const override { return dim_; }
  Index num_params() const override { return 1; }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override { return {"linear.variance"}; }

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

 private:
  Index dim_;
  double variance_;
};

}  // namespace tclvm::covariance
