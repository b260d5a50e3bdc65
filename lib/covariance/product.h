#pragma once
// Element-wise product k = k_1 * k_2 * ...: the gradient of part i is that part's contraction
// with G .* (product of the other parts' blocks).
#include "covariance/composite.h"

namespace tclvm::covariance {

class Product final : public Composite {
 public:
  explicit Product(std::vector<std::unique_ptr<Covariance>> parts);
  Product(const Product& other) = default;
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Product>(*this); }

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

std::unique_ptr<Covariance> make_product(std::initializer_list<const Covariance*> parts);

}  // namespace tclvm::covariance
