#include "covariance/rbf.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

Rbf::Rbf(Index input_dim, double inverse_width, double variance) : Stationary(input_dim) {
  if (input_dim < 1) throw Error("rbf: input dimension must be >= 1, got " + std::to_string(input_dim));
  inverse_width_ = require_positive("rbf", "inverse_width", inverse_width);
  variance_ = require_positive("rbf", "variance", variance);
}

Eigen::VectorXd Rbf::params() const {
  return Eigen::Vector2d(std::log(inverse_width_), std::log(variance_));
}

void Rbf::set_params(const Eigen::VectorXd& p) {
  check_param_count("rbf", p, 2);
  const double iw = positive_from_log("rbf", "inverse_width", p[0]);
  const double v = positive_from_log("rbf", "variance", p[1]);
  inverse_width_ = iw;
  variance_ = v;
}

std::vector<std::string> Rbf::param_names() const { return {"rbf.inverse_width", "rbf.variance"}; }

Eigen::VectorXd Rbf::weights() const { return Eigen::VectorXd::Constant(dim_, inverse_width_); }

void Rbf::map_gradient(const Eigen::VectorXd& dw, double dvariance, double /*dalpha: no shape*/,
                       Eigen::Ref<Eigen::VectorXd> dparams) const {
  // w_d = inverse_width for every d; d/d log theta = theta d/d theta.
  dparams[0] += inverse_width_ * dw.sum();
  dparams[1] += variance_ * dvariance;
}

}  // namespace tclvm::covariance
