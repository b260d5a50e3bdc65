#include "infer/predictive.h"

#include "util/error.h"

namespace tclvm::infer {

Predictive::Predictive(const covariance::Covariance& kernel, PredictiveState state)
    : kernel_(kernel.clone()), state_(std::move(state)) {
  const Index M = state_.inputs.rows();
  if (state_.weights.rows() != M || state_.Q.rows() != M || state_.Q.cols() != M)
    throw Error("Predictive: inputs are " + std::to_string(M) + " points but weights are " +
                std::to_string(state_.weights.rows()) + "x" + std::to_string(state_.weights.cols()) +
                " and Q is " + std::to_string(state_.Q.rows()) + "x" + std::to_string(state_.Q.cols()));
  if (state_.inputs.cols() != kernel_->input_dim())
    throw Error("Predictive: inputs have " + std::to_string(state_.inputs.cols()) +
                " columns, the kernel takes " + std::to_string(kernel_->input_dim()));
  U_ = cpu_.upload(state_.inputs);
}

Predictive::Predictive(const Predictive& o) : Predictive(*o.kernel_, o.state_) {}

void Predictive::predict(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean, Eigen::VectorXd& variance) const {
  if (Xs.cols() != latent_dim())
    throw Error("Predictive: points have " + std::to_string(Xs.cols()) + " columns, the latent space has " +
                std::to_string(latent_dim()));
  const auto X = cpu_.upload(Xs);
  auto K = cpu_.allocate(Xs.rows(), state_.inputs.rows());
  auto d = cpu_.allocate(Xs.rows(), 1);
  kernel_->cross(cpu_, X, U_, K);
  kernel_->diag(cpu_, X, d);
  const Eigen::MatrixXd Kxu = cpu_.download(K);
  mean = Kxu * state_.weights;
  variance = cpu_.download(d).col(0) - ((Kxu * state_.Q).cwiseProduct(Kxu)).rowwise().sum();
}

Eigen::MatrixXd Predictive::gradient(const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& dmean,
                                     const Eigen::VectorXd& dvariance) const {
  const Index n = Xs.rows();
  if (dmean.rows() != n || dmean.cols() != output_dim() || dvariance.size() != n)
    throw Error("Predictive::gradient: dmean is " + std::to_string(dmean.rows()) + "x" +
                std::to_string(dmean.cols()) + " and dvariance has " + std::to_string(dvariance.size()) +
                " entries for " + std::to_string(n) + " points of " + std::to_string(output_dim()) + " outputs");
  const auto X = cpu_.upload(Xs);
  auto K = cpu_.allocate(n, state_.inputs.rows());
  kernel_->cross(cpu_, X, U_, K);
  const Eigen::MatrixXd Kxu = cpu_.download(K);
  // dL/dK(x, U): through the mean, and through -k Q k^T in the variance.
  const Eigen::MatrixXd G = dmean * state_.weights.transpose() -
                            2.0 * dvariance.asDiagonal() * (Kxu * state_.Q);
  auto Gd = cpu_.upload(G);
  auto gd = cpu_.upload(dvariance);
  auto dX = cpu_.upload(Eigen::MatrixXd::Zero(n, latent_dim()));
  Eigen::VectorXd scratch = Eigen::VectorXd::Zero(kernel_->num_params());
  kernel_->cross_gradient(cpu_, X, U_, Gd, &dX, nullptr, scratch);
  kernel_->diag_gradient(cpu_, X, gd, &dX, scratch);
  return cpu_.download(dX);
}

}  // namespace tclvm::infer
