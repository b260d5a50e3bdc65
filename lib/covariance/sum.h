#pragma once
// k = k_1 + k_2 + ...: every block and gradient is the sum of the parts'.
#include "covariance/composite.h"

namespace tclvm::covariance {

class Sum final : public Composite {
 public:
  explicit Sum(std::vector<std::unique_ptr<Covariance>> parts);
  Sum(const Sum& other) = default;
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Sum>(*this); }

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
};

// Convenience: Sum of the given covariances (cloned).
std::unique_ptr<Covariance> make_sum(std::initializer_list<const Covariance*> parts);

}  // namespace tclvm::covariance
