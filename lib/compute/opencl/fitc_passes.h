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

 private:
  void do_set_outputs(const Eigen::MatrixXd& Y) override;
  FitcPassStatistics do_statistics(const FitcStatisticsArgs& a) override;
  FitcPassGradient do_gradient(const FitcStatisticsArgs& s, const FitcGradientArgs& a) override;
  void sum_partials(Index count, bool min_pair);
  OpenClBackend& b_;
  Index N_, D_, M_, q_, MP_, DP_, items_;
  FitcTuning tuning_;
  Index wstride_, pstride_;
  DeviceMatrix Ylanes_, Yrows_, yy_;  // Y in steps' lanes (fitc_gradient.cl), row-major padded (NP x DP), |y_r|^2 (N)
  DeviceMatrix fac_, gfac_;          // the packed host factors (fitc_common.cl)
  DeviceMatrix work_, partial_, out_;
  Eigen::MatrixXd fac_h_, gfac_h_;   // host packing space
};

}  // namespace tclvm::compute
