#pragma once
// Fused FITC row passes on a backend: the sums over data rows of a FITC evaluation
// (likelihood/fitc_factors.h) computed in two passes that recompute K_uf for a block of rows
// at a time, so that no N x M matrix exists and nothing but M x M / M x D results crosses to
// the host. OpenCL: kernels/fitc_statistics.cl, kernels/fitc_gradient.cl; the CPU backend:
// cpu/fitc_passes.cpp, the same formulas on Eigen blocks. A backend returns none from
// Backend::make_fitc_passes when they are switched off (TCLVM_FITC_TUNING=fused=0), and the
// likelihood then runs its unfused stages (the reference the passes are tested against).
//
// The covariance is the squared-exponential family plus a constant, written as
//   k(z, x) = variance exp(-0.5 sum_d w[d] (z_d - x_d)^2) + bias     (cross block)
// (diag K_ff comes from the covariance itself, so white noise is any kernel's business).
#include <Eigen/Dense>
#include <optional>

namespace tclvm::compute {

class DeviceMatrix;
using Index = Eigen::Index;

struct FitcCrossForm {
  Eigen::VectorXd w;    // per-dimension weights (q)
  double variance = 1;  // of the squared-exponential part
  double bias = 0;      // the constant part
};

// Sums over rows of the statistics pass (the definitions: likelihood/fitc_factors.h).
struct FitcPassStatistics {
  Eigen::MatrixXd VLV, VLY;  // M x M (symmetric), M x D
  double yLy = 0, log_det_lambda = 0;
  double min_lambda = 0;     // the smallest lambda_r (NaN when one is NaN) ...
  Index min_row = -1;        // ... and its row
};

// Raw contractions of the gradient pass with G_uf = dL/dK_uf, and its sums over rows.
struct FitcPassGradient {
  Eigen::MatrixXd VwV;  // sum_r w_r v_r v_r^T (M x M, symmetric)
  Eigen::MatrixXd dZ;   // dL/dZ through K_uf (M x q)
  Eigen::VectorXd dw;   // dL/dw[d] (q)
  double sum_GK = 0;    // sum G_uf .* K_rbf  (= variance dL/dvariance)
  double sum_G = 0;     // sum G_uf           (= dL/dbias)
  double sum_g = 0;     // sum_r g_r
  // sum(g) as Backend::sum reduces the g written (the same bits), when the passes read it
  // back with their own results (OpenCL: one device round trip fewer for the diag gradient).
  std::optional<double> sum_g_reduced;
};

// $TCLVM_FITC_TUNING, the words "rows=R items=I local=L fused=0|1" (any subset), parsed in
// one place for both backends: rows (a multiple of 8) is the rows per step or block, items
// and local the OpenCL launch geometry, fused=0 switches the passes off on both backends
// (before/after timings). Throws tclvm::Error naming a bad word.
struct FitcTuningWords {
  std::optional<int> rows, items, local;
  std::optional<bool> fused;
  bool any() const { return rows || items || local || fused; }
};
FitcTuningWords fitc_tuning_words();

// The statistics pass's arguments: X (N x q), Z (M x q) and dKff = diag K_ff (N x 1) on the
// passes' backend, the cross form k, Linv = L_uu^-1 (M x M, lower, host) and the noise
// 1/beta. The gradient pass continues the same evaluation from them, so they must outlive it.
struct FitcStatisticsArgs {
  const DeviceMatrix& X;
  const DeviceMatrix& Z;
  const DeviceMatrix& dKff;
  const FitcCrossForm& k;
  const Eigen::MatrixXd& Linv;
  double inv_beta;
};

// The gradient pass's host factors A^-1 (M x M), c = A^-1 VLY and Valpha = V alpha (M x D),
// and its outputs: it ACCUMULATES dX (N x q) through K_uf, writes g (N x 1) and, when dY is
// non-null, dY = C^-1 Y (N x D).
struct FitcGradientArgs {
  const Eigen::MatrixXd& Ainv;
  const Eigen::MatrixXd& c;
  const Eigen::MatrixXd& Valpha;
  DeviceMatrix& dX;
  DeviceMatrix& g;
  DeviceMatrix* dY;
};

// The shapes one set of passes is made for, and the checks of their calls' arguments
// (tclvm::Error naming the call and the shapes).
struct FitcPassShape {
  Index N, D, M, q;
  void check_outputs(const Eigen::MatrixXd& Y) const;
  void check_statistics(const FitcStatisticsArgs& a) const;
  void check_gradient(const FitcGradientArgs& a) const;
};

// Check once at the boundary (as covariance.h does): the public calls check their arguments
// against the shape and keep the statistics call for the gradient pass; a backend's passes
// implement the protected do_*, which check nothing.
class FitcPasses {
 public:
  virtual ~FitcPasses() = default;
  // The outputs Y (N x D) are the passes' own copy; set_outputs replaces them (same shape).
  void set_outputs(const Eigen::MatrixXd& Y);
  FitcPassStatistics statistics(const FitcStatisticsArgs& a);
  // After statistics() at the same parameters.
  FitcPassGradient gradient(const FitcGradientArgs& a);

 protected:
  explicit FitcPasses(const FitcPassShape& shape) : shape_(shape) {}
  virtual void do_set_outputs(const Eigen::MatrixXd& Y) = 0;
  virtual FitcPassStatistics do_statistics(const FitcStatisticsArgs& a) = 0;
  // s: the statistics call this gradient pass continues.
  virtual FitcPassGradient do_gradient(const FitcStatisticsArgs& s, const FitcGradientArgs& a) = 0;
  const FitcPassShape shape_;

 private:
  std::optional<FitcStatisticsArgs> last_;
};

}  // namespace tclvm::compute
