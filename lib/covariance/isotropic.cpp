#include "covariance/isotropic.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

IsotropicStationary::IsotropicStationary(std::string name, Index input_dim, compute::Profile profile,
                                         double inverse_width, double variance)
    : Stationary(input_dim, profile), name_(std::move(name)) {
  if (input_dim < 1) throw Error(name_ + ": input dimension must be >= 1, got " + std::to_string(input_dim));
  inverse_width_ = require_positive(name_, "inverse_width", inverse_width);
  variance_ = require_positive(name_, "variance", variance);
  if (has_shape()) profile_.alpha = require_positive(name_, "alpha", profile.alpha);
}

Eigen::VectorXd IsotropicStationary::params() const {
  Eigen::VectorXd p(num_params());
  p[0] = std::log(inverse_width_);
  p[1] = std::log(variance_);
  if (has_shape()) p[2] = std::log(profile_.alpha);
  return p;
}

void IsotropicStationary::set_params(const Eigen::VectorXd& p) {
  check_param_count(name_, p, num_params());
  const double iw = positive_from_log(name_, "inverse_width", p[0]);
  const double v = positive_from_log(name_, "variance", p[1]);
  const double a = has_shape() ? positive_from_log(name_, "alpha", p[2]) : profile_.alpha;
  inverse_width_ = iw;
  variance_ = v;
  profile_.alpha = a;
}

std::vector<std::string> IsotropicStationary::param_names() const {
  std::vector<std::string> n{name_ + ".inverse_width", name_ + ".variance"};
  if (has_shape()) n.push_back(name_ + ".alpha");
  return n;
}

void IsotropicStationary::map_gradient(const Eigen::VectorXd& dw, double dvariance, double dalpha,
                                       Eigen::Ref<Eigen::VectorXd> dparams) const {
  // w_d = inverse_width for every d; d/d log theta = theta d/d theta.
  dparams[0] += inverse_width_ * dw.sum();
  dparams[1] += variance_ * dvariance;
  if (has_shape()) dparams[2] += profile_.alpha * dalpha;
}

}  // namespace tclvm::covariance
