#include "likelihood/fitc_likelihood.h"

#include <cmath>
#include <sstream>

#include "covariance/checks.h"
#include "likelihood/jitter_cholesky.h"
#include "util/concurrent_tasks.h"
#include "util/error.h"

namespace tclvm::likelihood {

using compute::Transpose;

FitcStatistics& FitcStatistics::operator+=(const FitcStatistics& o) {
  if (rows == 0) return *this = o;
  if (o.VLV.rows() != VLV.rows() || o.VLY.cols() != VLY.cols())
    throw Error("FitcStatistics: cannot add statistics of " + std::to_string(o.VLV.rows()) + " inducing points and " +
                std::to_string(o.VLY.cols()) + " outputs to " + std::to_string(VLV.rows()) + " and " +
                std::to_string(VLY.cols()));
  VLV += o.VLV;
  VLY += o.VLY;
  yLy += o.yLy;
  log_det_lambda += o.log_det_lambda;
  rows += o.rows;
  return *this;
}

FitcGradientSums& FitcGradientSums::operator+=(const FitcGradientSums& o) {
  if (VwV.size() == 0) return *this = o;
  if (o.VwV.rows() != VwV.rows() || o.ddiag.size() != ddiag.size())
    throw Error("FitcGradientSums: cannot add sums of " + std::to_string(o.VwV.rows()) + " inducing points to " +
                std::to_string(VwV.rows()));
  VwV += o.VwV;
  sum_g += o.sum_g;
  ddiag += o.ddiag;
  return *this;
}

FitcLikelihood::FitcLikelihood(Backend& backend, Eigen::MatrixXd Y)
    : Likelihood(backend, std::move(Y)) {
  // Y^T (D x N): alpha^T = Y^T - c'^T K_uf has the layout of K_uf, so its per-point norms
  // are column dots and the G_uf update is a plain gemm.
  Yt_d_ = backend_.upload(Y_.transpose());
}

void FitcLikelihood::outputs_changed() {
  backend_.write(Y_.transpose(), Yt_d_);
  if (passes_) passes_->set_outputs(Y_);
}

void FitcLikelihood::ensure_workspace(Index M, Index q) {
  if (M == M_ && q == q_) return;
  Backend& b = backend_;
  const Index N = Y_.rows(), D = Y_.cols();
  for (DeviceMatrix* m : {&Kuu_d_, &Linv_d_, &Ainv_d_, &VLV_d_, &VwV_d_, &GKuu_d_}) *m = b.allocate(M, M);
  for (DeviceMatrix* m : {&VLY_d_, &c_d_, &FT_d_}) *m = b.allocate(M, D);
  for (DeviceMatrix* m : {&qd_d_, &dKff_d_, &h_d_, &aa_d_, &ilh_d_, &il_d_, &dil_d_, &w_h_d_, &g_d_})
    *m = b.allocate(N, 1);
  passes_ = b.make_fitc_passes(Y_, M, q);
  if (passes_) {
    dXs_d_ = b.allocate(N, q);
    dZs_d_ = b.allocate(M, q);
  }
  unfused_ready_ = false;
  M_ = M, q_ = q;
}

// The M x N buffers, made on the first unfused evaluation (never, on the fused path).
void FitcLikelihood::ensure_unfused_workspace() {
  if (unfused_ready_) return;
  for (DeviceMatrix* m : {&Kuf_d_, &V_d_, &VLh_d_, &VL_d_, &H_d_, &Vw_d_, &Gv_d_, &Vg_d_, &Guf_d_})
    *m = backend_.allocate(M_, Y_.rows());
  alphaT_d_ = backend_.allocate(Y_.cols(), Y_.rows());
  unfused_ready_ = true;
}

void FitcLikelihood::check_shapes(const DeviceMatrix& X, const DeviceMatrix& Z) const {
  if (X.rows() != Y_.rows())
    throw Error("FitcLikelihood::evaluate: X has " + std::to_string(X.rows()) + " rows, the data has " +
                std::to_string(Y_.rows()));
  if (Z.cols() != X.cols())
    throw Error("FitcLikelihood::evaluate: Z is " + std::to_string(Z.rows()) + "x" + std::to_string(Z.cols()) +
                ", X has " + std::to_string(X.cols()) + " columns");
}

double FitcLikelihood::evaluate(const DeviceMatrix& X, const DeviceMatrix* Z, const Covariance& k,
                                double log_beta, LikelihoodGradient* grad) {
  if (!Z) throw Error("FitcLikelihood::evaluate: inducing inputs Z are required");
  // X and Z go unchanged to every covariance call below: checked for NaN/inf once, the
  // answer read with K_uu (factorise_inducing confirms it before using anything read back).
  covariance::CheckedInputs checked(backend_, "FitcLikelihood::evaluate", {{"X", &X}, {"Z", Z}},
                                    covariance::CheckedInputs::Answer::Later);
  factorise_inducing(*Z, k, &checked);
  if (!share_) {
    const double value = combine(row_statistics(X, *Z, k, log_beta));
    if (!grad) return value;
    grad->dparams.setZero(k.num_params());
    finish_gradient(row_gradient(X, *Z, k, *grad), *Z, k, log_beta, *grad);
    return value;
  }
  // One share of rows split across processes (row_share.h): the sums of every share
  // before stages 3 and 5; the value and the finishing stage's terms counted by one share.
  const Index M = Z->rows(), D = Y_.cols();
  FitcStatistics s;
  std::string failure;
  try {
    s = row_statistics(X, *Z, k, log_beta);
  } catch (const NumericalError& e) {  // e.g. Lambda <= 0 in these rows: the others still sum
    failure = e.what();
    s.VLV = Eigen::MatrixXd::Zero(M, M);
    s.VLY = Eigen::MatrixXd::Zero(M, D);
  }
  sum_over_shares(*share_, s, failure);
  const double value = combine(s);
  const bool shared_terms = share_->adds_shared_terms();
  if (!grad) return shared_terms ? value : 0.0;
  grad->dparams.setZero(k.num_params());
  FitcGradientSums g = row_gradient(X, *Z, k, *grad);
  sum_over_shares(*share_, g);
  if (shared_terms) finish_gradient(g, *Z, k, log_beta, *grad);
  else grad->dlog_beta = 0;
  return shared_terms ? value : 0.0;
}

void FitcLikelihood::set_row_share(RowShare* share) { share_ = share; }

// The two sums of a share's evaluate(), in one layout for the shares with rows and those without.
void FitcLikelihood::sum_over_shares(RowShare& share, FitcStatistics& s, const std::string& failure) {
  const Index M = s.VLV.rows(), D = s.VLY.cols();
  Eigen::VectorXd buf(M * M + M * D + 3);
  buf << Eigen::Map<const Eigen::VectorXd>(s.VLV.data(), M * M), Eigen::Map<const Eigen::VectorXd>(s.VLY.data(), M * D),
      s.yLy, s.log_det_lambda, static_cast<double>(s.rows);
  share.sum(buf.data(), static_cast<std::size_t>(buf.size()), failure);
  s.VLV = Eigen::Map<const Eigen::MatrixXd>(buf.data(), M, M);
  s.VLY = Eigen::Map<const Eigen::MatrixXd>(buf.data() + M * M, M, D);
  s.yLy = buf[M * M + M * D];
  s.log_det_lambda = buf[M * M + M * D + 1];
  s.rows = static_cast<Index>(buf[M * M + M * D + 2]);
}

void FitcLikelihood::sum_over_shares(RowShare& share, FitcGradientSums& g) {
  const Index M = g.VwV.rows(), nk = g.ddiag.size();
  Eigen::VectorXd buf(M * M + 1 + nk);
  buf << Eigen::Map<const Eigen::VectorXd>(g.VwV.data(), M * M), g.sum_g, g.ddiag;
  share.sum(buf.data(), static_cast<std::size_t>(buf.size()), "");
  g.VwV = Eigen::Map<const Eigen::MatrixXd>(buf.data(), M, M);
  g.sum_g = buf[M * M];
  g.ddiag = buf.tail(nk);
}

bool FitcLikelihood::take_part_without_rows(Backend& b, RowShare& share, const DeviceMatrix& Z, const Covariance& k,
                                            double& jitter, Index D, bool with_gradient) {
  if (share.adds_shared_terms())
    throw Error("FitcLikelihood::take_part_without_rows: the share that adds the shared terms needs rows");
  // Stage 1 as the shares with rows run it, so that a K_uu that cannot be factorised fails
  // here too (before the sums, as there) and the jitter grows alike.
  const Index M = Z.rows();
  DeviceMatrix Kuu_d = b.allocate(M, M);
  k.square(b, Z, Kuu_d);
  Eigen::MatrixXd Lu;
  const bool grew = jitter_cholesky(b.download(Kuu_d), jitter, Lu, "FITC K_uu");
  FitcStatistics s;
  s.VLV = Eigen::MatrixXd::Zero(M, M);
  s.VLY = Eigen::MatrixXd::Zero(M, D);
  sum_over_shares(share, s, "");
  if (!with_gradient) return grew;
  FitcGradientSums g;
  g.VwV = Eigen::MatrixXd::Zero(M, M);
  g.ddiag = Eigen::VectorXd::Zero(k.num_params());
  sum_over_shares(share, g);
  return grew;
}

// Stage 1. Every N x M product below is a gemm/syrk with an M x M matrix formed here on
// the host (triangular solves with N right-hand sides are several times slower than gemm
// on both backends).
const FitcInducing& FitcLikelihood::factorise_inducing(const DeviceMatrix& Z, const Covariance& k,
                                                       covariance::CheckedInputs* checked) {
  const Index M = Z.rows();
  ensure_workspace(M, Z.cols());
  Backend& b = backend_;
  FitcInducing& u = inducing_;
  k.square(b, Z, Kuu_d_);
  b.download(Kuu_d_, u.Kuu);
  if (checked) checked->confirm();  // NaN in X or Z named before K_uu is used
  if (jitter_cholesky(u.Kuu, jitter_, u.Lu, "FITC K_uu")) jitter_grew_ = true;
  u.Linv = Eigen::MatrixXd::Identity(M, M);
  u.Lu.triangularView<Eigen::Lower>().solveInPlace(u.Linv);
  return u;  // L_uu^-1 goes to the device only for the unfused stages (row_statistics)
}

// lambda_i = diag K_ff - |v_i|^2 + 1/beta. diag Q_ff as the squared column norm of V stays
// accurate (and >= 0) when K_uu is ill-conditioned, unlike K_fu K_uu^-1 K_uf.
void FitcLikelihood::compute_lambda(const DeviceMatrix& X, const Covariance& k, double beta) {
  Backend& b = backend_;
  const Index N = X.rows();
  b.column_dots(V_d_, V_d_, qd_d_);
  k.diag(b, X, dKff_d_);
  const Eigen::VectorXd qd = b.download(qd_d_).col(0), dKff = b.download(dKff_d_).col(0);
  lambda_ = dKff - qd;
  lambda_.array() += 1.0 / beta;
  for (Index i = 0; i < N; ++i)
    if (!(lambda_[i] > 0)) {
      std::ostringstream s;
      s << "FITC Lambda[" << i << "] = " << lambda_[i] << " <= 0 (diag K_ff " << dKff[i] << ", diag Q_ff "
        << qd[i] << ", 1/beta " << 1 / beta << ")";
      throw NumericalError(s.str());
    }
  inv_lambda_ = lambda_.cwiseInverse();
}

// Stage 2: V Lambda^-1 V^T is one syrk of V Lambda^-1/2; V Lambda^-1 Y one gemm.
FitcStatistics FitcLikelihood::row_statistics(const DeviceMatrix& X, const DeviceMatrix& Z,
                                              const Covariance& k, double log_beta) {
  check_shapes(X, Z);
  if (Z.rows() != M_) throw Error("FitcLikelihood::row_statistics: call factorise_inducing first");
  if (!std::isfinite(log_beta)) throw NumericalError("FitcLikelihood: log beta is not finite");
  fused_kernel_ = passes_ ? FusedFitcKernel::of(k) : std::nullopt;
  if (fused_kernel_) return fused_statistics(X, Z, k, std::exp(log_beta));
  ensure_unfused_workspace();
  Backend& b = backend_;
  b.write(inducing_.Linv, Linv_d_);
  k.cross(b, Z, X, Kuf_d_);
  b.gemm(Transpose::No, Transpose::No, 1.0, Linv_d_, Kuf_d_, 0.0, V_d_);
  compute_lambda(X, k, std::exp(log_beta));
  b.write(inv_lambda_.cwiseSqrt(), ilh_d_);
  b.copy(V_d_, VLh_d_);
  b.scale_columns(ilh_d_, VLh_d_);
  b.syrk(Transpose::No, 1.0, VLh_d_, 0.0, VLV_d_);
  b.copy(VLh_d_, VL_d_);
  b.scale_columns(ilh_d_, VL_d_);
  b.gemm(Transpose::No, Transpose::Yes, 1.0, VL_d_, Yt_d_, 0.0, VLY_d_);
  FitcStatistics s;
  s.VLV = b.download(VLV_d_);
  s.VLY = b.download(VLY_d_);
  s.yLy = inv_lambda_.dot(yy_);
  s.log_det_lambda = lambda_.array().log().sum();
  s.rows = X.rows();
  return s;
}

// Stage 2 on the fused passes: the same sums, lambda checked from the smallest one.
FitcStatistics FitcLikelihood::fused_statistics(const DeviceMatrix& X, const DeviceMatrix& Z, const Covariance& k,
                                                double beta) {
  k.diag(backend_, X, dKff_d_);
  const compute::FitcPassStatistics r =
      passes_->statistics({X, Z, dKff_d_, fused_kernel_->form(), inducing_.Linv, 1.0 / beta});
  if (!(r.min_lambda > 0)) {
    std::ostringstream s;
    s << "FITC Lambda[" << r.min_row << "] = " << r.min_lambda << " <= 0 (1/beta " << 1 / beta << ")";
    throw NumericalError(s.str());
  }
  FitcStatistics s;
  s.VLV = r.VLV;
  s.VLY = r.VLY;
  s.yLy = r.yLy;
  s.log_det_lambda = r.log_det_lambda;
  s.rows = X.rows();
  return s;
}

// Stage 4 on the fused passes: dX accumulates on the device, dZ and the cross block's
// parameter part come back as contractions; the diag part is the kernel's own.
FitcGradientSums FitcLikelihood::fused_gradient(const DeviceMatrix& X, const Covariance& k, LikelihoodGradient& grad) {
  Backend& b = backend_;
  const FitcFactors& f = factors_;
  if (grad.dY && dY_d_.empty()) dY_d_ = b.allocate(Y_.rows(), Y_.cols());  // once
  if (!grad.dX) b.fill(0, dXs_d_);
  const compute::FitcPassGradient r =
      passes_->gradient({f.Ainv, f.c, f.Valpha, grad.dX ? *grad.dX : dXs_d_, g_d_, grad.dY ? &dY_d_ : nullptr});
  if (grad.dY) *grad.dY = b.download(dY_d_);
  if (grad.dZ) {
    b.write(r.dZ, dZs_d_);
    b.axpy(1.0, dZs_d_, *grad.dZ);
  }
  fused_kernel_->add_gradient(r, grad.dparams);
  FitcGradientSums sums{r.VwV, r.sum_g, Eigen::VectorXd::Zero(k.num_params())};
  covariance::Covariance::SharedReductions known;
  known.sum = r.sum_g_reduced;  // sum(g), when the passes read it back with their results
  k.diag_gradient(b, X, g_d_, grad.dX, sums.ddiag, r.sum_g_reduced ? &known : nullptr);
  return sums;
}

// Stage 3: |C| = |A| |Lambda|, tr(C^-1 Y Y^T) = y'Lambda^-1 y - tr(VLY^T A^-1 VLY).
double FitcLikelihood::combine(const FitcStatistics& total) {
  const Index M = inducing_.Linv.rows(), D = Y_.cols();
  if (total.VLV.rows() != M || total.VLY.cols() != D)
    throw Error("FitcLikelihood::combine: statistics of " + std::to_string(total.VLV.rows()) + " inducing points and " +
                std::to_string(total.VLY.cols()) + " outputs, expected " + std::to_string(M) + " and " +
                std::to_string(D));
  FitcFactors& f = factors_;
  f.A = total.VLV;
  f.A.diagonal().array() += 1.0;
  double no_jitter = 0;
  jitter_cholesky(f.A, no_jitter, f.La, "FITC A = I + V Lambda^-1 V^T");
  if (no_jitter != 0)  // A's eigenvalues are >= 1: failing means broken inputs
    throw NumericalError("FITC A = I + V Lambda^-1 V^T is not positive definite");
  // Two independent chains of about equal cost, on two threads (one core is idle here while
  // the OpenCL device waits for them; each product is Eigen's own either way: the same bits).
  double quad_A = 0;
  run_concurrently_or_throw({[&] {
                               f.c = f.La.triangularView<Eigen::Lower>().solve(total.VLY);
                               quad_A = f.c.squaredNorm();
                               f.La.transpose().triangularView<Eigen::Upper>().solveInPlace(f.c);
                               f.Valpha = total.VLY - f.A * f.c + f.c;
                               f.VaVa.noalias() = f.Valpha * f.Valpha.transpose();
                             },
                             [&] {
                               f.Ainv = Eigen::MatrixXd::Identity(M, M);
                               f.La.triangularView<Eigen::Lower>().solveInPlace(f.Ainv);
                               f.Ainv = (f.Ainv.transpose() * f.Ainv).eval();
                             }});
  const double logdetA = 2 * f.La.diagonal().array().log().sum();
  const double trace = total.yLy - quad_A;
  f.value = 0.5 * D * (total.rows * std::log(2 * M_PI) + logdetA + total.log_det_lambda) + 0.5 * trace;
  if (!std::isfinite(f.value)) throw NumericalError("FITC objective is not finite");
  return f.value;
}

// Stage 4. With alpha^T = (Y^T - c^T V) Lambda^-1, H = A^-1 V, h_i = v_i^T A^-1 v_i:
//   g = dL/dLambda = dL/d diag K_ff = 1/2 (D diag C^-1 - |alpha_i|^2) = D/2 Lambda^-1 - w,
//   w = D/2 h Lambda^-2 + |alpha_i|^2 / 2 >= 0  (so V diag(w) V^T is one syrk), and
//   G_uf = dL/dK_uf = L_uu^-T (D H Lambda^-1 - 2 V diag g) - F^T alpha^T.
FitcGradientSums FitcLikelihood::row_gradient(const DeviceMatrix& X, const DeviceMatrix& Z, const Covariance& k,
                                              LikelihoodGradient& grad) {
  if (grad.dparams.size() != k.num_params())
    throw Error("FitcLikelihood::row_gradient: dparams has " + std::to_string(grad.dparams.size()) +
                " entries, the kernel " + std::to_string(k.num_params()));
  if (fused_kernel_) return fused_gradient(X, k, grad);
  Backend& b = backend_;
  Eigen::VectorXd w;
  const Eigen::VectorXd g = row_weights(grad.dY, w);
  b.write(w.cwiseSqrt(), w_h_d_);
  b.copy(V_d_, Vw_d_);
  b.scale_columns(w_h_d_, Vw_d_);
  b.syrk(Transpose::No, 1.0, Vw_d_, 0.0, VwV_d_);
  b.write(static_cast<double>(Y_.cols()) * inv_lambda_, dil_d_);
  b.copy(H_d_, Gv_d_);
  b.scale_columns(dil_d_, Gv_d_);
  b.write(g, g_d_);
  b.copy(V_d_, Vg_d_);
  b.scale_columns(g_d_, Vg_d_);
  b.axpy(-2.0, Vg_d_, Gv_d_);
  b.gemm(Transpose::Yes, Transpose::No, 1.0, Linv_d_, Gv_d_, 0.0, Guf_d_);
  // F^T = L_uu^-T V alpha, here only: the fused passes fold it into their L_uu^-T product.
  b.write(inducing_.Linv.transpose() * factors_.Valpha, FT_d_);
  b.gemm(Transpose::No, Transpose::No, -1.0, FT_d_, alphaT_d_, 1.0, Guf_d_);
  k.cross_gradient(b, Z, X, Guf_d_, grad.dZ, grad.dX, grad.dparams);
  FitcGradientSums sums{b.download(VwV_d_), g.sum(), Eigen::VectorXd::Zero(k.num_params())};
  k.diag_gradient(b, X, g_d_, grad.dX, sums.ddiag);
  return sums;
}

// alpha^T and H on the device, then w and g (returned) per row; dY = C^-1 Y when asked.
Eigen::VectorXd FitcLikelihood::row_weights(Eigen::MatrixXd* dY, Eigen::VectorXd& w) {
  Backend& b = backend_;
  const double D = static_cast<double>(Y_.cols());
  b.write(factors_.c, c_d_);
  b.copy(Yt_d_, alphaT_d_);
  b.gemm(Transpose::Yes, Transpose::No, -1.0, c_d_, V_d_, 1.0, alphaT_d_);
  b.write(inv_lambda_, il_d_);
  b.scale_columns(il_d_, alphaT_d_);
  b.column_dots(alphaT_d_, alphaT_d_, aa_d_);
  if (dY) *dY = b.download(alphaT_d_).transpose();
  b.write(factors_.Ainv, Ainv_d_);
  b.gemm(Transpose::No, Transpose::No, 1.0, Ainv_d_, V_d_, 0.0, H_d_);
  b.column_dots(V_d_, H_d_, h_d_);
  const Eigen::VectorXd h = b.download(h_d_).col(0), aa = b.download(aa_d_).col(0);
  w = 0.5 * D * h.cwiseProduct(inv_lambda_).cwiseProduct(inv_lambda_) + 0.5 * aa;
  return 0.5 * D * inv_lambda_ - w;
}

// Stage 5: dL/dK_uu = -1/2 L_uu^-T [D (I - A^-1) - 2 V diag(g) V^T - (V alpha)(V alpha)^T] L_uu^-1,
// with V diag(g) V^T = D/2 (A - I) - V diag(w) V^T; d log beta = -sum g / beta. The kernel
// parameters' parts are added in the order of the unfused original (cross, K_uu, diag): a
// training run's path depends on the gradient's last bit.
void FitcLikelihood::finish_gradient(const FitcGradientSums& total, const DeviceMatrix& Z, const Covariance& k,
                                     double log_beta, LikelihoodGradient& grad) {
  const FitcFactors& f = factors_;
  const Eigen::MatrixXd& Linv = inducing_.Linv;
  const double D = static_cast<double>(Y_.cols());
  Eigen::MatrixXd AmI = f.A;
  AmI.diagonal().array() -= 1.0;
  // The product subtracted last, as Eigen evaluates "... - Valpha Valpha^T" itself (dst = the
  // rest, then dst -= the product): the same bits with it made in combine.
  Eigen::MatrixXd inner = -D * f.Ainv - D * AmI + 2.0 * total.VwV;
  inner -= f.VaVa;
  inner.diagonal().array() += D;
  Eigen::MatrixXd GKuu = Linv.transpose() * inner * Linv;
  GKuu = (-0.25 * (GKuu + GKuu.transpose())).eval();  // eval: transpose aliasing
  backend_.write(GKuu, GKuu_d_);
  k.square_gradient(backend_, Z, GKuu_d_, grad.dZ, grad.dparams);
  grad.dparams += total.ddiag;
  grad.dlog_beta = -total.sum_g / std::exp(log_beta);
}

// mean = K_*u L_uu^-T c, var = k_** - k_*u (K_uu^-1 - L_uu^-T A^-1 L_uu^-1) k_u*.
void FitcLikelihood::posterior(Eigen::MatrixXd& W, Eigen::MatrixXd& Q) const {
  if (M_ < 0 || factors_.c.size() == 0) throw Error("FitcLikelihood::posterior: call evaluate() first");
  const Eigen::MatrixXd& Linv = inducing_.Linv;
  const Index M = Linv.rows();
  W = Linv.transpose() * factors_.c;
  Q = Linv.transpose() * (Eigen::MatrixXd::Identity(M, M) - factors_.Ainv) * Linv;
  Q = (0.5 * (Q + Q.transpose())).eval();
}

}  // namespace tclvm::likelihood
