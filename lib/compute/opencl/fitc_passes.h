#pragma once
// FitcPasses on an OpenClBackend: the launches of kernels/fitc_statistics.cl and
// kernels/fitc_gradient.cl, their buffers (made once, here: none per evaluation) and the
// packing of the host factors into one upload per pass.
#include <memory>

#include "compute/backend.h"
#include "compute/fitc_passes.h"
#include "compute/opencl/tuning.h"

namespace tclvm::compute {

class OpenClBackend;

class OpenClFitcPasses final : public FitcPasses {
 public:
  OpenClFitcPasses(OpenClBackend& backend, const Eigen::MatrixXd& Y, Index M, Index q, const FitcTuning& tuning);
  void set_outputs(const Eigen::MatrixXd& Y) override;
  FitcPassStatistics statistics(const DeviceMatrix& X, const DeviceMatrix& Z, const FitcCrossForm& k,
                                const Eigen::MatrixXd& Linv, const DeviceMatrix& dKff, double inv_beta) override;
  FitcPassGradient gradient(const Eigen::MatrixXd& Ainv, const Eigen::MatrixXd& c, const Eigen::MatrixXd& Valpha,
                            DeviceMatrix& dX, DeviceMatrix& g, DeviceMatrix* dY) override;

 private:
  void sum_partials(Index count, bool min_pair);
  OpenClBackend& b_;
  FitcPassShape shape_;
  Index N_, D_, M_, q_, MP_, DP_, items_;
  FitcTuning tuning_;
  Index wstride_, pstride_;
  DeviceMatrix Y_, Yrows_, yy_;      // Y (N x D), Y row-major padded (NP x DP), |y_r|^2 (N)
  DeviceMatrix fac_, gfac_;          // the packed host factors (fitc_common.cl)
  DeviceMatrix work_, partial_, out_;
  Eigen::MatrixXd fac_h_, gfac_h_;   // host packing space
  // The statistics call the gradient pass continues (same parameters).
  const DeviceMatrix *X_ = nullptr, *Z_ = nullptr, *dKff_ = nullptr;
  FitcCrossForm form_;
  double inv_beta_ = 0;
};

}  // namespace tclvm::compute
