#include "likelihood/fitc_fused_kernel.h"

#include "covariance/bias.h"
#include "covariance/composite.h"
#include "covariance/rbf.h"
#include "covariance/rbf_ard.h"
#include "covariance/white.h"

namespace tclvm::likelihood {

std::optional<FusedFitcKernel> FusedFitcKernel::of(const covariance::Covariance& k) {
  std::vector<std::pair<const covariance::Covariance*, Eigen::Index>> parts;  // (part, parameter offset)
  const auto* sum = dynamic_cast<const covariance::Composite*>(&k);
  if (sum && sum->combination() == covariance::Composite::Combination::Sum) {
    for (std::size_t i = 0; i < sum->size(); ++i) parts.emplace_back(&sum->part(i), sum->offset(i));
  } else {
    parts.emplace_back(&k, 0);
  }
  FusedFitcKernel f;
  const Eigen::Index q = k.input_dim();
  for (const auto& [part, offset] : parts) {
    if (const auto* r = dynamic_cast<const covariance::Rbf*>(part)) {
      if (f.rbf_offset_ >= 0) return std::nullopt;  // one squared exponential only
      f.form_.w = Eigen::VectorXd::Constant(q, r->inverse_width());
      f.form_.variance = r->variance();
      f.rbf_offset_ = offset;
    } else if (const auto* a = dynamic_cast<const covariance::RbfArd*>(part)) {
      if (f.rbf_offset_ >= 0) return std::nullopt;
      f.form_.w = a->inverse_width() * a->input_scales();
      f.form_.variance = a->variance();
      f.rbf_offset_ = offset;
      f.ard_ = true;
    } else if (const auto* b = dynamic_cast<const covariance::Bias*>(part)) {
      f.form_.bias += b->variance();
      f.biases_.emplace_back(offset, b->variance());
    } else if (!dynamic_cast<const covariance::White*>(part)) {
      return std::nullopt;
    }
  }
  if (f.rbf_offset_ < 0) return std::nullopt;
  return f;
}

void FusedFitcKernel::add_gradient(const compute::FitcPassGradient& r, Eigen::Ref<Eigen::VectorXd> dparams) const {
  // d/d log theta = theta d/d theta; sum_GK = variance dL/dvariance.
  const Eigen::VectorXd wdw = form_.w.cwiseProduct(r.dw);
  dparams[rbf_offset_] += ard_ ? wdw.sum() : form_.w[0] * r.dw.sum();  // rbf: w_d = inverse width
  dparams[rbf_offset_ + 1] += r.sum_GK;
  if (ard_) dparams.segment(rbf_offset_ + 2, wdw.size()) += wdw;
  for (const auto& [offset, variance] : biases_) dparams[offset] += variance * r.sum_G;
}

}  // namespace tclvm::likelihood
