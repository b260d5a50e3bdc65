#pragma once
// RBF with automatic relevance determination, GPmat's parametrisation:
//   k(x, x') = variance * exp(-0.5 inverse_width sum_d s_d (x_d - x'_d)^2).
// Parameters: [log inverse_width, log variance, log s_0, ..., log s_{q-1}]. (GPmat puts the
// scales s_d through a sigmoid; every positive parameter here is in log space.)
#include "covariance/stationary.h"

namespace tclvm::covariance {

class RbfArd final : public Stationary {
 public:
  // input_scales empty: all ones.
  explicit RbfArd(Index input_dim, double inverse_width = 1, double variance = 1,
                  const Eigen::VectorXd& input_scales = {});
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<RbfArd>(*this); }
  std::string name() const override { return "rbfard"; }
  Index num_params() const override { return 2 + dim_; }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  double inverse_width() const { return inverse_width_; }
  const Eigen::VectorXd& input_scales() const { return scales_; }

 protected:
  Eigen::VectorXd weights() const override;
  void map_gradient(const Eigen::VectorXd& dw, double dvariance, double /*dalpha: no shape*/,
                    Eigen::Ref<Eigen::VectorXd> dparams) const override;

 private:
  double inverse_width_;
  Eigen::VectorXd scales_;
};

}  // namespace tclvm::covariance
