#pragma once
// The locally linear prior (priors/locally_linear.h) as a term of the objective, saved
// with its weights so a loaded model has exactly the prior it was trained with.
#include <memory>

#include "model/objective_term.h"
#include "priors/locally_linear.h"

namespace tclvm::model {

class LocallyLinearTerm final : public ParameterFreeTerm {
 public:
  explicit LocallyLinearTerm(priors::LocallyLinearPrior prior) : prior_(std::move(prior)) {}
  std::string name() const override { return "lle"; }
  std::string kind() const override { return "locally_linear"; }
  double evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                  Eigen::Ref<Eigen::VectorXd> dparams) override {
    return prior_.evaluate(X, dX);
  }
  void save(Archive& archive) const override;
  static std::unique_ptr<LocallyLinearTerm> load(const Archive& archive);

  const priors::LocallyLinearPrior& prior() const { return prior_; }

 private:
  priors::LocallyLinearPrior prior_;
};

}  // namespace tclvm::model
