#include "likelihood/full_gp_likelihood.h"

#include <cmath>

#include "covariance/checks.h"
#include "likelihood/jitter_cholesky.h"
#include "util/error.h"

namespace tclvm::likelihood {

FullGpLikelihood::FullGpLikelihood(Backend& backend, Eigen::MatrixXd Y, bool has_beta)
    : Likelihood(backend, std::move(Y)), has_beta_(has_beta) {
  const Index N = Y_.rows();
  K_d_ = backend_.allocate(N, N);
  W_d_ = backend_.allocate(N, N);
}

double FullGpLikelihood::evaluate(const DeviceMatrix& X, const DeviceMatrix*, const Covariance& k,
                                  double log_beta, LikelihoodGradient* grad) {
  const Index N = Y_.rows(), D = Y_.cols();
  if (X.rows() != N)
    throw Error("FullGpLikelihood::evaluate: X has " + std::to_string(X.rows()) +
                " rows, the data has " + std::to_string(N));
  Backend& b = backend_;
  const double beta = has_beta_ ? std::exp(log_beta) : 0;
  if (has_beta_ && !std::isfinite(log_beta)) throw NumericalError("FullGpLikelihood: log beta is not finite");
  Kinv_.resize(0, 0);
  const covariance::CheckedInputs checked(b, "FullGpLikelihood::evaluate", {{"X", &X}});  // once, not per call below
  k.square(b, X, K_d_);
  b.download(K_d_, K_);
  if (has_beta_) K_.diagonal().array() += 1.0 / beta;
  if (jitter_cholesky(K_, jitter_, L_, "full GP K_Y")) jitter_grew_ = true;
  alpha_ = L_.triangularView<Eigen::Lower>().solve(Y_);
  const double quad = alpha_.squaredNorm();
  L_.transpose().triangularView<Eigen::Upper>().solveInPlace(alpha_);
  const double logdet = 2 * L_.diagonal().array().log().sum();
  const double value = 0.5 * D * (N * std::log(2 * M_PI) + logdet) + 0.5 * quad;
  if (!std::isfinite(value)) throw NumericalError("full GP objective is not finite");
  if (!grad) return value;
  if (grad->dY) *grad->dY = alpha_;  // dL/dY = K^-1 Y
  // dL/dK = 1/2 (D K^-1 - alpha alpha^T)
  W_ = Eigen::MatrixXd::Identity(N, N);
  L_.triangularView<Eigen::Lower>().solveInPlace(W_);
  W_ = (0.5 * D) * (W_.transpose() * W_);
  W_.noalias() -= 0.5 * alpha_ * alpha_.transpose();
  b.write(W_, W_d_);
  grad->dparams.setZero(k.num_params());
  k.square_gradient(b, X, W_d_, grad->dX, grad->dparams);
  grad->dlog_beta = has_beta_ ? -W_.trace() / beta : 0.0;
  return value;
}

void FullGpLikelihood::posterior(Eigen::MatrixXd& W, Eigen::MatrixXd& Q) const {
  if (L_.size() == 0) throw Error("FullGpLikelihood::posterior: call evaluate() first");
  if (Kinv_.size() == 0) {  // O(N^3): once per evaluation, however many predictions follow
    Eigen::MatrixXd Linv = Eigen::MatrixXd::Identity(L_.rows(), L_.rows());
    L_.triangularView<Eigen::Lower>().solveInPlace(Linv);
    Kinv_ = Linv.transpose() * Linv;
  }
  W = alpha_;  // K_Y^-1 Y
  Q = Kinv_;   // K_Y^-1
}

}  // namespace tclvm::likelihood
