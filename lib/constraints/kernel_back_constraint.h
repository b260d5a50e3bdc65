#pragma once
// The kernel-regression back-constraint (section 6.1):
//   x_ij = sum_m a_jm k(f_i, f_m) + b_j,
// with a similarity k on per-point features f whose hyperparameters are fixed (following
// Lawrence & Quinonero-Candela): an RBF on the normalised poses, the periodic similarity
// on the phase, the transition similarity (eq. 6) on the frame index, or sums and
// products of them ("OR" and "AND" of similarities).
#include "constraints/back_constraint.h"
#include "covariance/covariance.h"

namespace tclvm::constraints {

class KernelBackConstraint : public BackConstraint {
 public:
  // features: N x p; similarity: a covariance on p-dimensional inputs (its square block,
  // white noise excluded, is the N x N similarity matrix, computed once on the host).
  KernelBackConstraint(std::vector<int> dims, Eigen::MatrixXd features,
                       std::unique_ptr<covariance::Covariance> similarity);
  KernelBackConstraint(const KernelBackConstraint& other);

  std::unique_ptr<BackConstraint> clone() const override;
  std::string name() const override;
  Index num_points() const override { return F_.rows(); }
  Index num_params() const override { return A_.size() + b_.size(); }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  void map(Eigen::MatrixXd& X) const override;
  void gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> dparams) const override;
  // Ridge regression of X0(:, dims) on the similarity matrix (ridge 1e-6 of its mean
  // diagonal, because a smooth similarity matrix is numerically singular).
  void fit(const Eigen::MatrixXd& X0) override;
  Eigen::MatrixXd map_new(const Eigen::MatrixXd& features) const override;

  const Eigen::MatrixXd& similarity_matrix() const { return K_; }
  const Eigen::MatrixXd& features() const { return F_; }
  const covariance::Covariance& similarity() const { return *similarity_; }

 private:
  Eigen::MatrixXd F_;
  std::unique_ptr<covariance::Covariance> similarity_;
  Eigen::MatrixXd K_;  // N x N, fixed
  Eigen::MatrixXd A_;  // N x k
  Eigen::VectorXd b_;  // k
};

}  // namespace tclvm::constraints
