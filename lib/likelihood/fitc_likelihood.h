#pragma once
// The FITC approximation (section 4; Snelson & Ghahramani 2006) in O(N M^2):
//   C = Q_ff + Lambda,  Q_ff = K_fu K_uu^-1 K_uf,  Lambda = diag(diag K_ff - diag Q_ff) + I/beta,
//   -log p(Y) = D/2 (N log 2 pi + log|C|) + 1/2 tr(C^-1 Y Y^T),
// with the GPmat white convention (white in K_uu's diagonal and diag K_ff, not in K_uf).
// Through V = L_uu^-1 K_uf and A = I + V Lambda^-1 V^T, |C| = |A| |Lambda| and
// C^-1 = Lambda^-1 - Lambda^-1 V^T A^-1 V Lambda^-1: no N x N matrix is ever formed.
// N x M work runs on the backend; M x M factorisations on the host (Eigen).
//
// One evaluation is five stages over the named factors of fitc_factors.h:
//   1 factorise_inducing  K_uu, L_uu                       (Z and the kernel only)
//   2 row_statistics      sums over this likelihood's rows (FitcStatistics)
//   3 combine             value and A, c from the sums of ALL rows
//   4 row_gradient        this likelihood's rows' share of the gradient (FitcGradientSums)
//   5 finish_gradient     the K_uu part and d log beta from the sums of ALL rows
// evaluate() runs them in order on one process. To spread the rows over processes, give
// each its own FitcLikelihood on its rows of Y and X, run 1 everywhere, sum the partial
// FitcStatistics of 2 (operator+=) before 3, and sum the FitcGradientSums, dZ and
// dparams that 4 leaves before 5 (dX and dY stay per process: they are the rows').
//
// On a backend with fused FITC passes (compute/fitc_passes.h: OpenCL) and a kernel they take
// (fitc_fused_kernel.h), stages 2 and 4 run as two passes over row blocks that recompute
// K_uf and keep no N x M matrix; elsewhere as the products below (the CPU reference).
#include <memory>
#include <optional>

#include "compute/fitc_passes.h"
#include "covariance/checks.h"
#include "likelihood/fitc_factors.h"
#include "likelihood/fitc_fused_kernel.h"
#include "likelihood/likelihood.h"
#include "likelihood/row_share.h"

namespace tclvm::likelihood {

class FitcLikelihood final : public Likelihood {
 public:
  FitcLikelihood(Backend& backend, Eigen::MatrixXd Y);
  std::string name() const override { return "fitc"; }
  bool uses_inducing() const override { return true; }
  double evaluate(const DeviceMatrix& X, const DeviceMatrix* Z, const Covariance& k,
                  double log_beta, LikelihoodGradient* gradient) override;
  void posterior(Eigen::MatrixXd& W, Eigen::MatrixXd& Q) const override;

  // --- the stages (see above); each needs the one before it at the same parameters ---
  // checked: inputs whose finiteness check is answered right after K_uu's download (with
  // that wait), before anything read back is used.
  const FitcInducing& factorise_inducing(const DeviceMatrix& Z, const Covariance& k,
                                         covariance::CheckedInputs* checked = nullptr);
  FitcStatistics row_statistics(const DeviceMatrix& X, const DeviceMatrix& Z, const Covariance& k,
                                double log_beta);
  double combine(const FitcStatistics& total);
  // Accumulates dX (these rows), dZ and dparams (sized k.num_params()) into grad, writes dY;
  // the diag part of dparams comes back in the sums.
  FitcGradientSums row_gradient(const DeviceMatrix& X, const DeviceMatrix& Z, const Covariance& k,
                                LikelihoodGradient& grad);
  // Accumulates the K_uu part and the sums' diag part into dZ and dparams, writes dlog_beta.
  void finish_gradient(const FitcGradientSums& total, const DeviceMatrix& Z, const Covariance& k,
                       double log_beta, LikelihoodGradient& grad);

  // Makes evaluate() one share of rows split across processes (row_share.h): it sums the
  // stages' row sums over every share and returns this share's part of the value and
  // gradient (the value and the finishing stage on the share that adds the shared terms).
  // Null: the whole data set. The share must outlive the evaluations.
  void set_row_share(RowShare* share);
  // A share that holds no rows of a likelihood split across processes (a GPDM activity
  // none of whose sequences is on this MPI rank) still takes part in every evaluation, so
  // that no share waits: this runs stage 1 (K_uu at Z with the jitter, in/out, as
  // jitter_cholesky takes it; a K_uu that fails fails here as on the others) and makes
  // the sums evaluate() makes, adding nothing (D outputs). Returns whether the jitter grew.
  // Throws NumericalError, as evaluate() does, when another share failed; refuses the share
  // that adds the shared terms (those need the factors).
  static bool take_part_without_rows(Backend& backend, RowShare& share, const DeviceMatrix& Z, const Covariance& k,
                                     double& jitter, Index D, bool with_gradient);

  const FitcInducing& inducing() const { return inducing_; }
  // Whether the last row_statistics() ran the backend's fused passes.
  bool fused() const { return fused_kernel_.has_value(); }
  const FitcFactors& factors() const { return factors_; }

 protected:
  void outputs_changed() override;

 private:
  static void sum_over_shares(RowShare& share, FitcStatistics& s, const std::string& failure);
  static void sum_over_shares(RowShare& share, FitcGradientSums& g);
  void check_shapes(const DeviceMatrix& X, const DeviceMatrix& Z) const;
  void ensure_workspace(Index M, Index q);
  void ensure_unfused_workspace();
  FitcStatistics fused_statistics(const DeviceMatrix& X, const DeviceMatrix& Z, const Covariance& k, double beta);
  FitcGradientSums fused_gradient(const DeviceMatrix& X, const Covariance& k, LikelihoodGradient& grad);
  void compute_lambda(const DeviceMatrix& X, const Covariance& k, double beta);
  Eigen::VectorXd row_weights(Eigen::MatrixXd* dY, Eigen::VectorXd& w);
  Index M_ = -1, q_ = -1;
  RowShare* share_ = nullptr;
  bool unfused_ready_ = false;
  std::unique_ptr<compute::FitcPasses> passes_;   // the backend's fused passes (null: none)
  std::optional<FusedFitcKernel> fused_kernel_;   // the kernel as their cross form, when fused
  DeviceMatrix dXs_d_, dZs_d_, dY_d_;  // fused: dX nobody asked for (N x q), dZ (M x q), dY (N x D)
  FitcInducing inducing_;
  FitcFactors factors_;
  // Per-row factors of this likelihood's rows, from stage 2 for stage 4.
  Eigen::VectorXd lambda_, inv_lambda_;  // lambda_i and 1 / lambda_i (N)
  // Device workspace, allocated once per M (the M x N ones only for the unfused stages);
  // each buffer holds one quantity.
  DeviceMatrix Kuu_d_, Linv_d_, Ainv_d_, VLV_d_, VwV_d_, GKuu_d_;   // M x M
  DeviceMatrix Kuf_d_, V_d_;     // K_uf, V = L_uu^-1 K_uf                          (M x N)
  DeviceMatrix VLh_d_, VL_d_;    // V Lambda^-1/2, V Lambda^-1
  DeviceMatrix H_d_, Vw_d_;      // A^-1 V, V diag(w)^1/2
  DeviceMatrix Gv_d_, Vg_d_;     // D H Lambda^-1 - 2 V diag(g), V diag(g)
  DeviceMatrix Guf_d_;           // dL/dK_uf = L_uu^-T Gv - F^T alpha^T
  DeviceMatrix VLY_d_, c_d_, FT_d_;        // M x D
  DeviceMatrix qd_d_, dKff_d_, h_d_, aa_d_;  // N x 1: diag Q_ff, diag K_ff, h_i, |alpha_i|^2
  DeviceMatrix ilh_d_, il_d_, dil_d_;      // N x 1: Lambda^-1/2, Lambda^-1, D Lambda^-1
  DeviceMatrix w_h_d_, g_d_;               // N x 1: w^1/2, g = dL/dlambda
  DeviceMatrix alphaT_d_, Yt_d_;           // alpha^T = (C^-1 Y)^T, Y^T (D x N)
};

}  // namespace tclvm::likelihood
