#include "likelihood/fitc_likelihood.h"

#include <cmath>
#include <sstream>

#include "likelihood/jitter_cholesky.h"
#include "util/error.h"

namespace tclvm::likelihood {

using compute::Transpose;

FitcLikelihood::FitcLikelihood(Backend& backend, Eigen::MatrixXd Y)
    : Likelihood(backend, std::move(Y)) {
  // Y^T (D x N): alpha^T = Y^T - c'^T K_uf has the layout of K_uf, so its per-point norms
  // are column dots and the G_uf update is a plain gemm.
  Yt_ = backend_.upload(Y_.transpose());
}

void FitcLikelihood::outputs_changed() { backend_.write(Y_.transpose(), Yt_); }

void FitcLikelihood::ensure_workspace(Index M) {
  if (M == M_) return;
  Backend& b = backend_;
  const Index N = Y_.rows(), D = Y_.cols();
  Kuu_ = b.allocate(M, M);
  KuuInv_d_ = b.allocate(M, M);
  Sigma_d_ = b.allocate(M, M);
  A_d_ = b.allocate(M, M);
  GKuu_d_ = b.allocate(M, M);
  VgVt_d_ = b.allocate(M, M);
  Kuf_ = b.allocate(M, N);
  V_ = b.allocate(M, N);
  W1_ = b.allocate(M, N);
  W2_ = b.allocate(M, N);
  B_d_ = b.allocate(M, D);
  c_d_ = b.allocate(M, D);
  FT_d_ = b.allocate(M, D);
  nvec1_ = b.allocate(N, 1);
  nvec2_ = b.allocate(N, 1);
  alphaT_ = b.allocate(D, N);
  M_ = M;
}

double FitcLikelihood::evaluate(const DeviceMatrix& X, const DeviceMatrix* Z, const Covariance& k,
                                double log_beta, LikelihoodGradient* grad) {
  if (!Z) throw Error("FitcLikelihood::evaluate: inducing inputs Z are required");
  const Index N = Y_.rows(), D = Y_.cols(), M = Z->rows();
  if (X.rows() != N)
    throw Error("FitcLikelihood::evaluate: X has " + std::to_string(X.rows()) +
                " rows, the data has " + std::to_string(N));
  if (Z->cols() != X.cols())
    throw Error("FitcLikelihood::evaluate: Z is " + std::to_string(Z->rows()) + "x" +
                std::to_string(Z->cols()) + ", X has " + std::to_string(X.cols()) + " columns");
  if (!std::isfinite(log_beta)) throw NumericalError("FitcLikelihood: log beta is not finite");
  ensure_workspace(M);
  Backend& b = backend_;
  const double beta = std::exp(log_beta);
  // Every N x M product is a gemm/syrk with an M x M matrix formed on the host from the
  // Cholesky factors (triangular solves with N right-hand sides are several times slower
  // than gemm on both backends). diag Q_ff is the squared column norm of V = L_uu^-1 K_uf,
  // which stays accurate (and >= 0) when K_uu is ill-conditioned, unlike K_fu K_uu^-1 K_uf.
  k.square(b, *Z, Kuu_);
  b.download(Kuu_, Kuu_h_);
  if (jitter_cholesky(Kuu_h_, jitter_, Lu_, "FITC K_uu")) jitter_grew_ = true;
  Linv_ = Eigen::MatrixXd::Identity(M, M);
  Lu_.triangularView<Eigen::Lower>().solveInPlace(Linv_);
  b.write(Linv_, KuuInv_d_);

  k.cross(b, *Z, X, Kuf_);
  b.gemm(Transpose::No, Transpose::No, 1.0, KuuInv_d_, Kuf_, 0.0, V_);  // V = L_uu^-1 K_uf
  b.column_dots(V_, V_, nvec1_);
  b.download(nvec1_, tmpN_);
  qd_ = tmpN_.col(0);
  k.diag(b, X, nvec2_);
  b.download(nvec2_, tmpN_);
  dKff_ = tmpN_.col(0);
  lambda_ = dKff_ - qd_;
  lambda_.array() += 1.0 / beta;
  for (Index i = 0; i < N; ++i)
    if (!(lambda_[i] > 0)) {
      std::ostringstream s;
      s << "FITC Lambda[" << i << "] = " << lambda_[i] << " <= 0 (diag K_ff " << dKff_[i]
        << ", diag Q_ff " << qd_[i] << ", 1/beta " << 1 / beta << ")";
      throw NumericalError(s.str());
    }
  inv_lambda_ = lambda_.cwiseInverse();

  // A = I + V Lambda^-1 V^T (syrk of V Lambda^-1/2); then W1 = V Lambda^-1, B = W1 Y.
  b.write(inv_lambda_.cwiseSqrt(), nvec1_);
  b.copy(V_, W1_);
  b.scale_columns(nvec1_, W1_);
  b.syrk(Transpose::No, 1.0, W1_, 0.0, A_d_);
  b.scale_columns(nvec1_, W1_);
  b.gemm(Transpose::No, Transpose::Yes, 1.0, W1_, Yt_, 0.0, B_d_);
  b.download(A_d_, A_);
  b.download(B_d_, B_);
  A_.diagonal().array() += 1.0;
  {
    double no_jitter = 0;
    jitter_cholesky(A_, no_jitter, La_, "FITC A = I + V Lambda^-1 V^T");
    if (no_jitter != 0)  // A's eigenvalues are >= 1: failing means broken inputs
      throw NumericalError("FITC A = I + V Lambda^-1 V^T is not positive definite");
  }
  c_ = La_.triangularView<Eigen::Lower>().solve(B_);
  const double quad_A = c_.squaredNorm();  // tr(B^T A^-1 B)
  La_.transpose().triangularView<Eigen::Upper>().solveInPlace(c_);

  const double log2pi = std::log(2 * M_PI);
  const double logdetA = 2 * La_.diagonal().array().log().sum();
  const double logdetLambda = lambda_.array().log().sum();
  const double trace = inv_lambda_.dot(yy_) - quad_A;
  const double value = 0.5 * D * (N * log2pi + logdetA + logdetLambda) + 0.5 * trace;
  if (!std::isfinite(value)) throw NumericalError("FITC objective is not finite");
  if (!grad) return value;

  // alpha^T = (C^-1 Y)^T = (Y^T - c^T V) Lambda^-1   (D x N), |alpha_i|^2 its column norms.
  b.write(c_, c_d_);
  b.copy(Yt_, alphaT_);
  b.gemm(Transpose::Yes, Transpose::No, -1.0, c_d_, V_, 1.0, alphaT_);
  b.write(inv_lambda_, nvec1_);
  b.scale_columns(nvec1_, alphaT_);
  b.column_dots(alphaT_, alphaT_, nvec2_);
  b.download(nvec2_, tmpN_);
  const Eigen::VectorXd aa = tmpN_.col(0);
  if (grad->dY) *grad->dY = b.download(alphaT_).transpose();  // dL/dY = C^-1 Y

  // W1 = H = A^-1 V; h = diag(V^T A^-1 V).
  Eigen::MatrixXd Ainv = Eigen::MatrixXd::Identity(M, M);
  La_.triangularView<Eigen::Lower>().solveInPlace(Ainv);
  Ainv = (Ainv.transpose() * Ainv).eval();
  b.write(Ainv, Sigma_d_);
  b.gemm(Transpose::No, Transpose::No, 1.0, Sigma_d_, V_, 0.0, W1_);
  b.column_dots(V_, W1_, nvec1_);
  b.download(nvec1_, tmpN_);
  const Eigen::VectorXd h = tmpN_.col(0);
  // g = dL/dLambda = dL/d diag K_ff = 1/2 (D diag C^-1 - |alpha_i|^2) = D/2 Lambda^-1 - w,
  // w = D/2 h Lambda^-2 + |alpha_i|^2 / 2 >= 0, so V diag(g) V^T = D/2 (A - I) - V diag(w) V^T
  // is one syrk (half a gemm).
  const Eigen::VectorXd w = 0.5 * D * h.cwiseProduct(inv_lambda_).cwiseProduct(inv_lambda_) + 0.5 * aa;
  g_ = 0.5 * D * inv_lambda_ - w;
  b.write(w.cwiseSqrt(), nvec1_);
  b.copy(V_, W2_);
  b.scale_columns(nvec1_, W2_);
  b.syrk(Transpose::No, 1.0, W2_, 0.0, VgVt_d_);  // V diag(w) V^T

  // G_uf = L_uu^-T (D H Lambda^-1 - 2 V diag g) - F^T alpha^T, F^T = L_uu^-T V alpha.
  b.write(D * inv_lambda_, nvec1_);
  b.scale_columns(nvec1_, W1_);
  b.copy(V_, W2_);
  b.write(g_, nvec2_);
  b.scale_columns(nvec2_, W2_);
  b.axpy(-2.0, W2_, W1_);
  b.gemm(Transpose::Yes, Transpose::No, 1.0, KuuInv_d_, W1_, 0.0, W2_);
  const Eigen::MatrixXd Valpha = B_ - A_ * c_ + c_;  // V alpha = B - (A - I) c
  const Eigen::MatrixXd FT = Linv_.transpose() * Valpha;
  b.write(FT, FT_d_);
  b.gemm(Transpose::No, Transpose::No, -1.0, FT_d_, alphaT_, 1.0, W2_);  // W2 = G_uf

  // dL/dK_uu = -1/2 L_uu^-T [D (I - A^-1) - 2 V diag(g) V^T - (V alpha)(V alpha)^T] L_uu^-1
  b.download(VgVt_d_, VgVt_);  // V diag(w) V^T
  Eigen::MatrixXd AmI = A_;
  AmI.diagonal().array() -= 1.0;
  Eigen::MatrixXd inner = -D * Ainv - D * AmI + 2.0 * VgVt_ - Valpha * Valpha.transpose();
  inner.diagonal().array() += D;
  Eigen::MatrixXd GKuu = Linv_.transpose() * inner * Linv_;
  GKuu = (-0.25 * (GKuu + GKuu.transpose())).eval();  // eval: transpose aliasing
  b.write(GKuu, GKuu_d_);

  grad->dparams.setZero(k.num_params());
  k.cross_gradient(b, *Z, X, W2_, grad->dZ, grad->dX, grad->dparams);
  k.square_gradient(b, *Z, GKuu_d_, grad->dZ, grad->dparams);
  k.diag_gradient(b, X, nvec2_, grad->dX, grad->dparams);  // nvec2_ holds g
  grad->dlog_beta = -g_.sum() / beta;
  return value;
}

void FitcLikelihood::predict(const Eigen::MatrixXd& Xs, const DeviceMatrix& X, const DeviceMatrix* Z,
                             const Covariance& k, Eigen::MatrixXd& mean, Eigen::VectorXd& variance) {
  if (M_ < 0 || !Z) throw Error("FitcLikelihood::predict: call evaluate() first, with Z");
  if (Xs.cols() != X.cols())
    throw Error("FitcLikelihood::predict: new points have " + std::to_string(Xs.cols()) +
                " columns, the latent space has " + std::to_string(X.cols()));
  Backend& b = backend_;
  const Index n = Xs.rows();
  DeviceMatrix Xs_d = b.upload(Xs), Kus = b.allocate(M_, n), ds = b.allocate(n, 1);
  k.cross(b, *Z, Xs_d, Kus);
  k.diag(b, Xs_d, ds);
  Eigen::MatrixXd Ku = b.download(Kus);
  const Eigen::VectorXd kss = b.download(ds).col(0);
  // mean = K_*u L_uu^-T c ; var = k_** - |L_uu^-1 k_u*|^2 + |La^-1 L_uu^-1 k_u*|^2
  Lu_.triangularView<Eigen::Lower>().solveInPlace(Ku);     // L_uu^-1 K_u*
  mean = Ku.transpose() * c_;
  Eigen::MatrixXd T = La_.triangularView<Eigen::Lower>().solve(Ku);
  variance = kss - Ku.colwise().squaredNorm().transpose() + T.colwise().squaredNorm().transpose();
}

void FitcLikelihood::posterior(Eigen::MatrixXd& W, Eigen::MatrixXd& Q) const {
  if (M_ < 0) throw Error("FitcLikelihood::posterior: call evaluate() first");
  const Index M = Lu_.rows();
  Eigen::MatrixXd Ainv = Eigen::MatrixXd::Identity(M, M);
  La_.triangularView<Eigen::Lower>().solveInPlace(Ainv);
  Ainv = (Ainv.transpose() * Ainv).eval();
  W = Linv_.transpose() * c_;                                 // L_uu^-T A^-1 B
  Q = Linv_.transpose() * (Eigen::MatrixXd::Identity(M, M) - Ainv) * Linv_;  // K_uu^-1 - Sigma
  Q = (0.5 * (Q + Q.transpose())).eval();
}

}  // namespace tclvm::likelihood
