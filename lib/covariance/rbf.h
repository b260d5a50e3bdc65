#pragma once
// Isotropic RBF, GPmat's parametrisation: k(x, x') = variance * exp(-0.5 inverse_width |x - x'|^2).
// Parameters: [log inverse_width, log variance].
#include "covariance/stationary.h"

namespace tclvm::covariance {

class Rbf final : public Stationary {
 public:
  explicit Rbf(Index input_dim, double inverse_width = 1, double variance = 1);
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Rbf>(*this); }
  std::string name() const override { return "rbf"; }
  Index num_params() const override { return 2; }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  double inverse_width() const { return inverse_width_; }

 protected:
  Eigen::VectorXd weights() const override;
  void map_gradient(const Eigen::VectorXd& dw, double dvariance, double /*dalpha: no shape*/,
                    Eigen::Ref<Eigen::VectorXd> dparams) const override;

 private:
  double inverse_width_;
};

}  // namespace tclvm::covariance
