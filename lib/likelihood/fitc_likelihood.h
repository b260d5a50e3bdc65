#pragma once
// The FITC approximation (section 4; Snelson & Ghahramani 2006) in O(N M^2):
//   C = Q_ff + Lambda,  Q_ff = K_fu K_uu^-1 K_uf,  Lambda = diag(diag K_ff - diag Q_ff) + I/beta,
//   -log p(Y) = D/2 (N log 2 pi + log|C|) + 1/2 tr(C^-1 Y Y^T),
// with the GPmat white convention (white in K_uu's diagonal and diag K_ff, not in K_uf).
// Through V = L_uu^-1 K_uf and A = I + V Lambda^-1 V^T, |C| = |A| |Lambda| and
// C^-1 = Lambda^-1 - Lambda^-1 V^T A^-1 V Lambda^-1: no N x N matrix is ever formed.
// N x M work runs on the backend; M x M factorisations on the host (Eigen).
#include "likelihood/likelihood.h"

namespace tclvm::likelihood {

class FitcLikelihood final : public Likelihood {
 public:
  FitcLikelihood(Backend& backend, Eigen::MatrixXd Y);
  std::string name() const override { return "fitc"; }
  bool uses_inducing() const override { return true; }
  double evaluate(const DeviceMatrix& X, const DeviceMatrix* Z, const Covariance& k,
                  double log_beta, LikelihoodGradient* gradient) override;
  void predict(const Eigen::MatrixXd& Xs, const DeviceMatrix& X, const DeviceMatrix* Z,
               const Covariance& k, Eigen::MatrixXd& mean, Eigen::VectorXd& variance) override;
  void posterior(Eigen::MatrixXd& W, Eigen::MatrixXd& Q) const override;

 protected:
  void outputs_changed() override;

 private:
  void ensure_workspace(Index M);
  Index M_ = -1;
  // Device workspace (allocated once per M): M x N, M x M, N x 1, M x D.
  DeviceMatrix Kuu_, KuuInv_d_, Sigma_d_, Kuf_, V_, W1_, W2_, A_d_, B_d_, c_d_, FT_d_, GKuu_d_, VgVt_d_;
  DeviceMatrix nvec1_, nvec2_, alphaT_, Yt_;
  // Host state of the last evaluation (for gradients and prediction).
  Eigen::MatrixXd Kuu_h_, Lu_, Linv_, A_, La_, B_, c_, VgVt_, tmpN_;
  Eigen::VectorXd dKff_, qd_, lambda_, inv_lambda_, g_;
};

}  // namespace tclvm::likelihood
