#include "likelihood/fitc_likelihood.h"

#include <cmath>
#include <sstream>

#include "likelihood/jitter_cholesky.h"
#include "util/error.h"

namespace tclvm::likelihood {

using compute::Transpose;

FitcLikelihood::FitcLikelihood(Backend& backend, Eigen::MatrixXd Y)
    : Likelihood(backend, std::move(Y)) {}

void FitcLikelihood::ensure_workspace(Index M) {
  if (M == M_) return;
  Backend& b = backend_;
  const Index N = Y_.rows(), D = Y_.cols();
  Kuu_ = b.allocate(M, M);
  Lu_d_ = b.allocate(M, M);
  La_d_ = b.allocate(M, M);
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
  alpha_ = b.allocate(N, D);
  alpha2_ = b.allocate(N, D);
  onesD_ = b.upload(Eigen::VectorXd::Ones(D));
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

  // K_uu on the host, factorised with jitter if needed.
  k.square(b, *Z, Kuu_);
  b.download(Kuu_, Kuu_h_);
  if (jitter_cholesky(Kuu_h_, jitter_, Lu_, "FITC K_uu")) jitter_grew_ = true;
  b.write(Lu_, Lu_d_);

  // V = L_uu^-1 K_uf; diag Q_ff = column norms of V.
  k.cross(b, *Z, X, Kuf_);
  b.copy(Kuf_, V_);
  b.trsm_lower(Transpose::No, Lu_d_, V_);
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

  // A = I + V Lambda^-1 V^T (syrk of V Lambda^-1/2).
  b.write(inv_lambda_.cwiseSqrt(), nvec1_);
  b.copy(V_, W1_);
  b.scale_columns(nvec1_, W1_);
  b.syrk(Transpose::No, 1.0, W1_, 0.0, A_d_);
  b.download(A_d_, A_);
  A_.diagonal().array() += 1.0;
  {
    double no_jitter = 0;
    jitter_cholesky(A_, no_jitter, La_, "FITC A = I + V Lambda^-1 V^T");
    if (no_jitter != 0) {
      // A's eigenvalues are >= 1: failing here means the inputs are broken, not conditioning.
      throw NumericalError("FITC A = I + V Lambda^-1 V^T is not positive definite");
    }
  }
  // B = V Lambda^-1 Y (W1 becomes V Lambda^-1); c = A^-1 B.
  b.scale_columns(nvec1_, W1_);
  b.gemm(Transpose::No, Transpose::No, 1.0, W1_, Yd_, 0.0, B_d_);
  b.download(B_d_, B_);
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

  // alpha = C^-1 Y = Lambda^-1 (Y - V^T c)   (N x D)
  b.write(c_, c_d_);
  b.copy(Yd_, alpha_);
  b.gemm(Transpose::Yes, Transpose::No, -1.0, V_, c_d_, 1.0, alpha_);
  b.write(inv_lambda_, nvec1_);
  b.scale_rows(nvec1_, alpha_);
  // |alpha_i|^2 per row.
  b.copy(alpha_, alpha2_);
  b.hadamard(alpha_, alpha2_);
  b.gemv(Transpose::No, 1.0, alpha2_, onesD_, 0.0, nvec2_);
  b.download(nvec2_, tmpN_);
  const Eigen::VectorXd aa = tmpN_.col(0);

  // U = La^-1 V gives diag(V^T A^-1 V); then H = La^-T U = A^-1 V (in W1).
  b.write(La_, La_d_);
  b.copy(V_, W1_);
  b.trsm_lower(Transpose::No, La_d_, W1_);
  b.column_dots(W1_, W1_, nvec1_);
  b.download(nvec1_, tmpN_);
  // g = dL/dLambda = dL/d diag K_ff = 1/2 (D diag C^-1 - |alpha_i|^2)
  g_ = 0.5 * (D * (inv_lambda_ - inv_lambda_.cwiseProduct(inv_lambda_).cwiseProduct(tmpN_.col(0))) - aa);
  b.trsm_lower(Transpose::Yes, La_d_, W1_);

  // G_uf = L_uu^-T (D H Lambda^-1 - 2 V diag g) - F^T alpha^T, F^T = L_uu^-T (V alpha).
  b.write(D * inv_lambda_, nvec1_);
  b.scale_columns(nvec1_, W1_);
  b.copy(V_, W2_);
  b.write(g_, nvec2_);
  b.scale_columns(nvec2_, W2_);
  b.gemm(Transpose::No, Transpose::Yes, 1.0, V_, W2_, 0.0, VgVt_d_);  // V diag(g) V^T
  b.axpy(-2.0, W2_, W1_);
  b.trsm_lower(Transpose::Yes, Lu_d_, W1_);
  // V alpha = B - (A - I) c, all M x D on the host.
  const Eigen::MatrixXd Valpha = B_ - A_ * c_ + c_;
  const Eigen::MatrixXd FT = Lu_.transpose().triangularView<Eigen::Upper>().solve(Valpha);
  b.write(FT, FT_d_);
  b.gemm(Transpose::No, Transpose::Yes, -1.0, FT_d_, alpha_, 1.0, W1_);  // W1 = G_uf

  // dL/dK_uu = -1/2 L_uu^-T [D (I - A^-1) - 2 V diag(g) V^T - (V alpha)(V alpha)^T] L_uu^-1
  b.download(VgVt_d_, VgVt_);
  Eigen::MatrixXd Ainv = Eigen::MatrixXd::Identity(M, M);
  La_.triangularView<Eigen::Lower>().solveInPlace(Ainv);
  Ainv = (Ainv.transpose() * Ainv).eval();
  Eigen::MatrixXd inner = -D * Ainv - 2.0 * VgVt_ - Valpha * Valpha.transpose();
  inner.diagonal().array() += D;
  Eigen::MatrixXd GKuu = Lu_.transpose().triangularView<Eigen::Upper>().solve(inner);
  GKuu = Lu_.transpose().triangularView<Eigen::Upper>().solve(GKuu.transpose().eval()).transpose().eval();
  GKuu = (-0.25 * (GKuu + GKuu.transpose())).eval();  // eval: transpose aliasing
  b.write(GKuu, GKuu_d_);

  grad->dparams.setZero(k.num_params());
  k.cross_gradient(b, *Z, X, W1_, grad->dZ, grad->dX, grad->dparams);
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

}  // namespace tclvm::likelihood
