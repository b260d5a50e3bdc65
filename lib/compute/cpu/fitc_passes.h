#pragma once
// FitcPasses on the CpuBackend: the formulas of kernels/fitc_statistics.cl and
// kernels/fitc_gradient.cl as Eigen products on blocks of data rows. A block's K_fu, V and
// the gradient's per-row factors live in a few `rows` x M matrices made once; nothing grows
// with N but the passes' copy of Y (so N = 10^6, M = 500 fits in a few GiB, where the
// unfused stages' N x M matrices need tens).
//
// Layout: the kernels keep "lanes" (element (j, r) of the step at j * ROWS + r); here a
// block is row-major in the data's sense, R x M with row r the data row r0 + r, i.e. the
// block of K_fu = K_uf^T, so that each of the kernels' per-row matrix-vector products is
// one Eigen product over the block's rows.
//
// The lambda check differs from the kernels' in which row it names: the first row whose
// lambda_r is not > 0, as the unfused stages name it (so that a row share's message under
// MPI names the row one process names), else the smallest lambda_r.
#include "compute/backend.h"
#include "compute/fitc_passes.h"

namespace tclvm::compute {

class CpuBackend;

class CpuFitcPasses final : public FitcPasses {
 public:
  // rows: data rows per block (the last block has the rest).
  CpuFitcPasses(CpuBackend& backend, const Eigen::MatrixXd& Y, Index M, Index q, Index rows);

 private:
  void do_set_outputs(const Eigen::MatrixXd& Y) override;
  FitcPassStatistics do_statistics(const FitcStatisticsArgs& a) override;
  FitcPassGradient do_gradient(const FitcStatisticsArgs& s, const FitcGradientArgs& a) override;
  void cross_block(const FitcStatisticsArgs& s, Index r0, Index R);
  CpuBackend& b_;
  Index rows_;
  Eigen::MatrixXd Y_;   // the outputs (N x D)
  Eigen::VectorXd yy_;  // |y_r|^2 (N)
  Eigen::RowVectorXd bias_s_;  // bias (L_uu^-1 1)^T: the constant part of each row of V
  // One block's workspace (rows_ x M; the last block uses the top rows).
  Eigen::MatrixXd K_, V_, U_, G_;  // sq.-exp. part of K_fu; V^T; scaled copies of V^T; G_uf^T
  Eigen::MatrixXd alpha_, gx_;     // alpha rows (R x D); dX of the block (R x q)
  Eigen::ArrayXd lambda_, r2_, t_, diff_;
};

}  // namespace tclvm::compute
