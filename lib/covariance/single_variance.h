#pragma once
// What bias, white and linear share: a covariance on input_dim inputs whose one
// hyperparameter is a positive variance. Parameters: [log variance], named "<name>.variance".
// The diagonal defaults to bias's and white's, k(x, x) = variance; linear overrides it.
#include "covariance/covariance.h"

namespace tclvm::covariance {

class SingleVariance : public Covariance {
 public:
  std::string name() const override { return name_; }
  Index input_dim() const override { return dim_; }
  Index num_params() const override { return 1; }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override { return {name_ + ".variance"}; }
  double variance() const { return variance_; }

 protected:
  // Throws naming `name` when input_dim < 1 or the variance is not positive and finite.
  SingleVariance(std::string name, Index input_dim, double variance);
  // diag = variance whatever the inputs: only the variance has a gradient, variance * sum(g).
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
  std::string name_;
  Index dim_;
  double variance_;
};

}  // namespace tclvm::covariance
