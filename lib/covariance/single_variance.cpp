#include "covariance/single_variance.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

SingleVariance::SingleVariance(std::string name, Index input_dim, double variance)
    : name_(std::move(name)), dim_(input_dim) {
  if (input_dim < 1) throw Error(name_ + ": input dimension must be >= 1, got " + std::to_string(input_dim));
  variance_ = require_positive(name_, "variance", variance);
}

Eigen::VectorXd SingleVariance::params() const { return Eigen::VectorXd::Constant(1, std::log(variance_)); }

void SingleVariance::set_params(const Eigen::VectorXd& p) {
  check_param_count(name_, p, 1);
  variance_ = positive_from_log(name_, "variance", p[0]);
}

void SingleVariance::do_diag(Backend& b, const DeviceMatrix&, DeviceMatrix& d) const { b.fill(variance_, d); }

void SingleVariance::do_diag_gradient(Backend& b, const DeviceMatrix&, Contraction c) const {
  c.dparams[0] += variance_ * sum_of_G(b, c);
}

}  // namespace tclvm::covariance
