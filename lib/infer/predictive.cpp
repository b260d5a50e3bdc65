#include "infer/predictive.h"

#include "likelihood/posterior.h"
#include "util/error.h"

namespace tclvm::infer {

namespace {
// dL/dX (n x q) at the points X: G = dL/dK(X, U) through the kernel's cross block, then
// `variance_block` adds the contraction of the variance's own block (its diagonal for
// gradient, the square block for joint_gradient). The kernel's dparams are not wanted.
template <class VarianceBlock>
Eigen::MatrixXd latent_gradient(compute::CpuBackend& cpu, const covariance::Covariance& k, const compute::DeviceMatrix& X,
                                const compute::DeviceMatrix& U, const Eigen::MatrixXd& G, VarianceBlock variance_block) {
  const auto Gd = cpu.upload(G);
  auto dX = cpu.upload(Eigen::MatrixXd::Zero(X.rows(), X.cols()));
  Eigen::VectorXd scratch = Eigen::VectorXd::Zero(k.num_params());
  k.cross_gradient(cpu, X, U, Gd, &dX, nullptr, scratch);
  variance_block(dX, scratch);
  return cpu.download(dX);
}
}  // namespace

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

Predictive Predictive::with_output_scales(const Eigen::RowVectorXd& c) const {
  if (c.size() != output_dim())
    throw Error("predictive: " + std::to_string(c.size()) + " output scales for " + std::to_string(output_dim()) +
                " outputs");
  if (!c.allFinite()) throw Error("predictive: an output scale is not finite");
  PredictiveState s = state_;
  s.weights = s.weights * c.asDiagonal();
  return Predictive(*kernel_, std::move(s));
}

void Predictive::check_points(const Eigen::MatrixXd& Xs) const {
  if (Xs.cols() != latent_dim())
    throw Error("Predictive: points have " + std::to_string(Xs.cols()) + " columns, the latent space has " +
                std::to_string(latent_dim()));
}

Eigen::MatrixXd Predictive::cross(const compute::DeviceMatrix& X, Index n) const {
  auto K = cpu_.allocate(n, state_.inputs.rows());
  kernel_->cross(cpu_, X, U_, K);
  return cpu_.download(K);
}

void Predictive::predict(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean, Eigen::VectorXd& variance) const {
  check_points(Xs);
  const auto X = cpu_.upload(Xs);
  auto d = cpu_.allocate(Xs.rows(), 1);
  kernel_->diag(cpu_, X, d);
  likelihood::posterior_mean_variance(cross(X, Xs.rows()), cpu_.download(d).col(0), state_.weights, state_.Q, mean,
                                      variance);
}

void Predictive::predict_joint(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean, Eigen::MatrixXd& covariance) const {
  check_points(Xs);
  const auto X = cpu_.upload(Xs);
  auto K = cpu_.allocate(Xs.rows(), Xs.rows());
  kernel_->square(cpu_, X, K);  // the white kernel on its diagonal, as in diag()
  likelihood::posterior_mean_covariance(cross(X, Xs.rows()), cpu_.download(K), state_.weights, state_.Q, mean,
                                        covariance);
}

namespace {
void check_dmean(const Eigen::MatrixXd& dmean, Index n, Index D, const char* who) {
  if (dmean.rows() != n || dmean.cols() != D)
    throw Error(std::string(who) + ": dmean is " + std::to_string(dmean.rows()) + "x" + std::to_string(dmean.cols()) +
                " for " + std::to_string(n) + " points of " + std::to_string(D) + " outputs");
}
}  // namespace

Eigen::MatrixXd Predictive::gradient(const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& dmean,
                                     const Eigen::VectorXd& dvariance) const {
  const Index n = Xs.rows();
  check_points(Xs);
  check_dmean(dmean, n, output_dim(), "Predictive::gradient");
  if (dvariance.size() != n)
    throw Error("Predictive::gradient: dvariance has " + std::to_string(dvariance.size()) + " entries for " +
                std::to_string(n) + " points");
  const auto X = cpu_.upload(Xs);
  const Eigen::MatrixXd Kxu = cross(X, n);
  // dL/dK(x, U): through the mean, and through -k Q k^T in the variance.
  const Eigen::MatrixXd G = dmean * state_.weights.transpose() -
                            2.0 * dvariance.asDiagonal() * (Kxu * state_.Q);
  const auto gd = cpu_.upload(dvariance);
  return latent_gradient(cpu_, *kernel_, X, U_, G, [&](compute::DeviceMatrix& dX, Eigen::VectorXd& scratch) {
    kernel_->diag_gradient(cpu_, X, gd, &dX, scratch);
  });
}

Eigen::MatrixXd Predictive::joint_gradient(const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& dmean,
                                           const Eigen::MatrixXd& dcovariance) const {
  const Index n = Xs.rows();
  check_points(Xs);
  check_dmean(dmean, n, output_dim(), "Predictive::joint_gradient");
  if (dcovariance.rows() != n || dcovariance.cols() != n)
    throw Error("Predictive::joint_gradient: dcovariance is " + std::to_string(dcovariance.rows()) + "x" +
                std::to_string(dcovariance.cols()) + " for " + std::to_string(n) + " points");
  const auto X = cpu_.upload(Xs);
  const Eigen::MatrixXd Kxu = cross(X, n);
  const Eigen::MatrixXd S = 0.5 * (dcovariance + dcovariance.transpose());
  // dL/dK(X, U): through the mean, and through -K(X, U) Q K(U, X) (S and Q symmetric).
  const Eigen::MatrixXd G = dmean * state_.weights.transpose() - 2.0 * S * Kxu * state_.Q;
  const auto Sd = cpu_.upload(S);
  return latent_gradient(cpu_, *kernel_, X, U_, G, [&](compute::DeviceMatrix& dX, Eigen::VectorXd& scratch) {
    kernel_->square_gradient(cpu_, X, Sd, &dX, scratch);
  });
}

}  // namespace tclvm::infer
