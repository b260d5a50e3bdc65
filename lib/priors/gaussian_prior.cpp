#include "priors/gaussian_prior.h"

#include <cmath>
#include <memory>

#include "util/error.h"

namespace tclvm::model {

GaussianPrior::GaussianPrior(double variance) : variance_(variance) {
  if (!(variance > 0) || !std::isfinite(variance))
    throw Error("GaussianPrior: variance = " + std::to_string(variance) + ", must be finite and > 0");
}

double GaussianPrior::evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX, Eigen::Ref<Eigen::VectorXd>) {
  if (dX) *dX += X / variance_;
  return 0.5 * X.squaredNorm() / variance_ + 0.5 * X.size() * std::log(2 * M_PI * variance_);
}

void GaussianPrior::save(Archive& a) const { a.put(name() + ".variance", variance_); }

std::unique_ptr<GaussianPrior> GaussianPrior::load(const Archive& a, const std::string& name) {
  return std::make_unique<GaussianPrior>(a.scalar(name + ".variance"));
}

}  // namespace tclvm::model
