#pragma once
// The likelihoods of the authors' sequence reconstruction (GPmat's
// fgplvmSequenceLogLikelihood and gpDynamicsSequenceLogLikelihood): the T test points are
// one joint Gaussian under the GP posterior, not T independent ones.
//  - mapping: for each output column d, its present entries P_d are
//      y[P_d, d] ~ N(mean[P_d, d], cov[P_d, P_d] + noise I),   cov the T x T posterior
//    covariance of f at the test points (predictive.h);
//  - dynamics: the T-1 steps x[t] -> x[t+1] (or x[t+1] - x[t]) of the latent sequence,
//      x_out[:, j] ~ N(mean[:, j], cov_dyn(X_in) + noise I) for every latent column j.
// frame_negative_log_likelihood / dynamics_negative_log_likelihood (reconstruct.h) are
// the same densities with the off-diagonal covariance dropped: frames independent given X.
#include <Eigen/Dense>
#include <string>

#include "infer/reconstruct.h"

namespace tclvm::infer {

// sum_d -log N(R[P_d, d] | 0, C[P_d, P_d] + noise I), P_d the rows of column d that
// `present` marks (columns with the same rows share one Cholesky). When non-null, dR
// (T x D) and dC (T x T) ACCUMULATE the gradients; dR is zero at absent entries.
double joint_gaussian_negative_log_likelihood(const Eigen::MatrixXd& C, double noise, const Eigen::MatrixXd& R,
                                              const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& present,
                                              Eigen::MatrixXd* dR, Eigen::MatrixXd* dC, const std::string& what);

// -log p(Y_present | X) with the joint posterior covariance; dX += its gradient.
double sequence_negative_log_likelihood(const Predictive& mapping, double noise_variance, const Eigen::MatrixXd& X,
                                        const Eigen::MatrixXd& Y, const Observed& observed, Eigen::MatrixXd* dX);

// -log p(x[1..T-1] | x[0]) under the dynamics with the joint covariance of the T-1 steps;
// dX += its gradient.
double dynamics_sequence_negative_log_likelihood(const DynamicsPredictive& dynamics, const Eigen::MatrixXd& X,
                                                 Eigen::MatrixXd* dX);

}  // namespace tclvm::infer
