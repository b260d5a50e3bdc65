#pragma once
// The GP posterior at new latent points (the formula of likelihood/posterior.h on the state a
// trained likelihood leaves) and the joint covariance of n points, with gradients with
// respect to those points; the authors' sequence reconstruction uses the joint one.
// Reconstruction and simulation work on short sequences of latent points, so this runs on
// the host (CPU backend, n x M blocks).
#include <Eigen/Dense>
#include <memory>

#include "compute/cpu/cpu_backend.h"
#include "covariance/covariance.h"

namespace tclvm::infer {

using Eigen::Index;

// What a trained likelihood leaves behind for prediction.
struct PredictiveState {
  Eigen::MatrixXd inputs;   // U: M x q
  Eigen::MatrixXd weights;  // W: M x D
  Eigen::MatrixXd Q;        // M x M, symmetric
};

class Predictive {
 public:
  Predictive(const covariance::Covariance& kernel, PredictiveState state);
  Predictive(const Predictive& other);

  Index latent_dim() const { return state_.inputs.cols(); }
  Index output_dim() const { return state_.weights.cols(); }

  // mean: n x D, variance: n (of f, without the observation noise).
  void predict(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean, Eigen::VectorXd& variance) const;
  // Given dL/dmean (n x D) and dL/dvariance (n), returns dL/dXs (n x q).
  Eigen::MatrixXd gradient(const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& dmean,
                           const Eigen::VectorXd& dvariance) const;

  // mean: n x D, covariance: n x n (of f, without the observation noise).
  void predict_joint(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean, Eigen::MatrixXd& covariance) const;
  // Given dL/dmean (n x D) and dL/dcovariance (n x n, symmetric), returns dL/dXs (n x q).
  Eigen::MatrixXd joint_gradient(const Eigen::MatrixXd& Xs, const Eigen::MatrixXd& dmean,
                                 const Eigen::MatrixXd& dcovariance) const;

  const PredictiveState& state() const { return state_; }
  // The same posterior with output column j's mean multiplied by c(j) (the variance is
  // shared by the columns and unchanged): with the observations scaled alike, a likelihood
  // that weighs column j's residual by c(j)^2.
  Predictive with_output_scales(const Eigen::RowVectorXd& c) const;

 private:
  std::unique_ptr<covariance::Covariance> kernel_;
  PredictiveState state_;
  mutable compute::CpuBackend cpu_;
  compute::DeviceMatrix U_;
  Eigen::MatrixXd cross(const compute::DeviceMatrix& X, Index n) const;  // K(X, U), n x M
  void check_points(const Eigen::MatrixXd& Xs) const;
};

}  // namespace tclvm::infer
