#pragma once
// The multi-layer perceptron back-constraint: X(:, dims) = tanh(F W1 + b1) W2 + b2,
// H hidden tanh units and a linear output (the published Table 1 runs used H = 10 on the
// normalised 59-dim poses).
#include "constraints/back_constraint.h"

namespace tclvm::constraints {

class MlpBackConstraint : public BackConstraint {
 public:
  // features: N x p (one row per training point). seed: the random hidden layer of fit().
  MlpBackConstraint(std::vector<int> dims, Eigen::MatrixXd features, int hidden_units,
                    unsigned seed = 1);

  std::unique_ptr<BackConstraint> clone() const override;
  std::string name() const override;
  Index num_points() const override { return F_.rows(); }
  Index num_params() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  // A random hidden layer (weights ~ N(0, 1/p), biases ~ N(0, 1)), then the output layer
  // by least squares.
  void fit(const Eigen::MatrixXd& X0) override;
  Eigen::MatrixXd map_new(const Eigen::MatrixXd& features) const override;

  int hidden_units() const { return static_cast<int>(W1_.cols()); }
  const Eigen::MatrixXd& features() const { return F_; }

 protected:
  Eigen::MatrixXd do_map() const override;
  void do_gradient(const Eigen::MatrixXd& G, Eigen::Ref<Eigen::VectorXd> dparams) const override;

 private:
  Eigen::MatrixXd hidden(const Eigen::MatrixXd& F) const;  // tanh(F W1 + b1)

  Eigen::MatrixXd F_;
  Eigen::MatrixXd W1_;  // p x H
  Eigen::VectorXd b1_;  // H
  Eigen::MatrixXd W2_;  // H x k
  Eigen::VectorXd b2_;  // k
  unsigned seed_;
};

}  // namespace tclvm::constraints
