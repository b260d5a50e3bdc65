#include "compute/cpu/fitc_passes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "compute/cpu/cpu_backend.h"
#include "compute/cpu/sqexp_columns.h"
#include "util/error.h"

namespace tclvm::compute {

CpuFitcPasses::CpuFitcPasses(CpuBackend& b, const Eigen::MatrixXd& Y, Index M, Index q, Index rows)
    : FitcPasses({Y.rows(), Y.cols(), M, q}), b_(b), rows_(std::max<Index>(1, rows)) {
  const Index R = std::min(rows_, std::max<Index>(Y.rows(), 1));
  for (Eigen::MatrixXd* m : {&K_, &V_, &U_, &G_}) m->resize(R, M);
  alpha_.resize(R, Y.cols());
  set_outputs(Y);
}

void CpuFitcPasses::do_set_outputs(const Eigen::MatrixXd& Y) {
  Y_ = Y;
  yy_ = Y.rowwise().squaredNorm();
}

// The rows [r0, r0 + R) as fitc_cross8 and fitc_matvec8 (shape 1) of fitc_common.cl make
// them, then lambda as both kernels do: K = the squared-exponential part of K_fu,
// V^T = (K + bias) L_uu^-T = K L_uu^-T + bias s^T, lambda_r = diag K_ff(r) - |v_r|^2 + 1/beta.
void CpuFitcPasses::cross_block(const FitcStatisticsArgs& s, Index r0, Index R) {
  const auto x = b_.host(s.X, "fitc passes", "X").middleRows(r0, R);
  const Eigen::MatrixXd& z = b_.host(s.Z, "fitc passes", "Z");
  auto K = K_.topRows(R);
  auto V = V_.topRows(R);
  for (Index j = 0; j < shape_.M; ++j) cpu_sqexp::cross_column(x, z, j, s.k.w, s.k.variance, r2_, K.col(j));
  V.noalias() = K * s.Linv.transpose().triangularView<Eigen::Upper>();
  V.rowwise() += bias_s_;
  lambda_ = b_.host(s.dKff, "fitc passes", "dKff").col(0).segment(r0, R).array() -
            V.rowwise().squaredNorm().array() + s.inv_beta;
}

// tclvm_fitc_statistics (kernels/fitc_statistics.cl) over blocks of rows:
//   VLV = sum_r v_r v_r^T / lambda_r, VLY = sum_r v_r y_r^T / lambda_r,
//   yLy = sum_r |y_r|^2 / lambda_r, log det Lambda = sum_r log lambda_r, the smallest lambda.
FitcPassStatistics CpuFitcPasses::do_statistics(const FitcStatisticsArgs& a) {
  bias_s_ = a.k.bias * a.Linv.rowwise().sum().transpose();
  const Index N = shape_.N, M = shape_.M;
  FitcPassStatistics s;
  s.VLV = Eigen::MatrixXd::Zero(M, M);
  s.VLY = Eigen::MatrixXd::Zero(M, shape_.D);
  s.min_lambda = std::numeric_limits<double>::infinity();
  for (Index r0 = 0; r0 < N; r0 += rows_) {
    const Index R = std::min(rows_, N - r0);
    cross_block(a, r0, R);
    for (Index i = 0; i < R && s.min_lambda > 0; ++i)  // the first row not > 0 stays, else the smallest
      if (!(lambda_[i] > 0) || lambda_[i] < s.min_lambda) {
        s.min_lambda = lambda_[i];
        s.min_row = r0 + i;
      }
    const Eigen::ArrayXd inv = lambda_.inverse();
    s.yLy += (inv * yy_.segment(r0, R).array()).sum();
    s.log_det_lambda += lambda_.log().sum();
    auto V = V_.topRows(R);
    auto U = U_.topRows(R);
    U.noalias() = inv.matrix().asDiagonal() * V;                           // v_r / lambda_r
    s.VLV.triangularView<Eigen::Lower>() += V.transpose() * U;             // fitc_rank_update(VT, UR)
    s.VLY.noalias() += U.transpose() * Y_.middleRows(r0, R);               // fitc_rank_update(UT, Y)
  }
  s.VLV.triangularView<Eigen::StrictlyUpper>() = s.VLV.transpose();
  return s;
}

// tclvm_fitc_gradient (kernels/fitc_gradient.cl) over blocks of rows: per row
//   alpha_r = (y_r - c^T v_r) / lambda_r, h_r = v_r^T A^-1 v_r,
//   w_r = D/2 h_r / lambda_r^2 + |alpha_r|^2 / 2, g_r = D / (2 lambda_r) - w_r,
//   G_uf(:, r) = L_uu^-T (D A^-1 v_r / lambda_r - 2 g_r v_r - (V alpha) alpha_r),
// G_uf contracted with the squared-exponential block to X, Z and the weights, variance and
// bias, and VwV = sum_r w_r v_r v_r^T, sum_r g_r.
FitcPassGradient CpuFitcPasses::do_gradient(const FitcStatisticsArgs& s, const FitcGradientArgs& a) {
  const Eigen::MatrixXd &Ainv = a.Ainv, &c = a.c, &Valpha = a.Valpha;
  const Index N = shape_.N, M = shape_.M, q = shape_.q;
  const double D = static_cast<double>(shape_.D);
  const Eigen::MatrixXd& X = b_.host(s.X, "fitc passes", "X");
  const Eigen::MatrixXd& Z = b_.host(s.Z, "fitc passes", "Z");
  Eigen::MatrixXd& dXh = b_.host(a.dX, "fitc gradient", "dX");
  Eigen::MatrixXd& gh = b_.host(a.g, "fitc gradient", "g");
  Eigen::MatrixXd* dYh = a.dY ? &b_.host(*a.dY, "fitc gradient", "dY") : nullptr;
  FitcPassGradient r;
  r.VwV = Eigen::MatrixXd::Zero(M, M);
  r.dZ = Eigen::MatrixXd::Zero(M, q);
  r.dw = Eigen::VectorXd::Zero(q);
  for (Index r0 = 0; r0 < N; r0 += rows_) {
    const Index R = std::min(rows_, N - r0);
    cross_block(s, r0, R);
    auto K = K_.topRows(R), V = V_.topRows(R), H = U_.topRows(R), G = G_.topRows(R);
    auto alpha = alpha_.topRows(R);
    const Eigen::ArrayXd inv = lambda_.inverse();
    H.noalias() = V * Ainv;  // rows: (A^-1 v_r)^T
    const Eigen::ArrayXd h = V.cwiseProduct(H).rowwise().sum().array();
    alpha = Y_.middleRows(r0, R);
    alpha.noalias() -= V * c;
    alpha = inv.matrix().asDiagonal() * alpha;
    if (dYh) dYh->middleRows(r0, R) = alpha;
    const Eigen::ArrayXd wr = 0.5 * D * h * inv * inv + 0.5 * alpha.rowwise().squaredNorm().array();
    const Eigen::ArrayXd gr = 0.5 * D * inv - wr;
    gh.col(0).segment(r0, R) = gr.matrix();
    r.sum_g += gr.sum();
    G.noalias() = wr.matrix().asDiagonal() * V;                  // w_r v_r (G_ as scratch)
    r.VwV.triangularView<Eigen::Lower>() += V.transpose() * G;  // fitc_rank_update(VT, WR)
    // L_uu^T G_uf, row-wise: D A^-1 v / lambda - 2 g v - (V alpha) alpha; then G_uf = L_uu^-T (...).
    H = (D * inv).matrix().asDiagonal() * H;
    H.noalias() -= (2.0 * gr).matrix().asDiagonal() * V;
    H.noalias() -= alpha * Valpha.transpose();
    G.noalias() = H * s.Linv.triangularView<Eigen::Lower>();  // fitc_matvec8 shape 2 with L_uu^-T
    // The contraction with the squared-exponential block (the kernel's loop over j).
    const auto x = X.middleRows(r0, R);
    gx_.setZero(R, q);
    for (Index j = 0; j < M; ++j) {
      t_ = G.col(j).array() * K.col(j).array();
      r.sum_G += G.col(j).sum();
      r.sum_GK += t_.sum();
      cpu_sqexp::contract_column(x, Z, j, s.k.w, t_, diff_, &gx_, &r.dZ, &r.dw);
    }
    dXh.middleRows(r0, R) += gx_;
  }
  r.VwV.triangularView<Eigen::StrictlyUpper>() = r.VwV.transpose();
  return r;
}

}  // namespace tclvm::compute
