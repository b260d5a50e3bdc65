#pragma once
// Isotropic Gaussian prior on the latent positions, p(X) = prod_i N(x_i | 0, variance I):
// the term 1/(2 variance) |X|_F^2 + N q/2 log(2 pi variance). No parameters.
// An objective term of the model (namespace tclvm::model, built into tclvm_model), kept
// in lib/priors/ beside the other priors on X.
#include <memory>

#include "model/objective_term.h"

namespace tclvm::model {

class GaussianPrior final : public ParameterFreeTerm {
 public:
  explicit GaussianPrior(double variance = 1.0);
  std::string name() const override { return "x_prior"; }
  std::string kind() const override { return "gaussian_prior"; }
  double evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                  Eigen::Ref<Eigen::VectorXd> dparams) override;
  void save(Archive& archive) const override;
  static std::unique_ptr<GaussianPrior> load(const Archive& archive, const std::string& name);
  double variance() const { return variance_; }

 private:
  double variance_;
};

}  // namespace tclvm::model
