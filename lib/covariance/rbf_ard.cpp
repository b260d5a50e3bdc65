#include "covariance/rbf_ard.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

RbfArd::RbfArd(Index input_dim, double inverse_width, double variance,
               const Eigen::VectorXd& input_scales)
    : Stationary(input_dim) {
  if (input_dim < 1)
    throw Error("rbfard: input dimension must be >= 1, got " + std::to_string(input_dim));
  inverse_width_ = require_positive("rbfard", "inverse_width", inverse_width);
  variance_ = require_positive("rbfard", "variance", variance);
  if (input_scales.size() == 0) {
    scales_ = Eigen::VectorXd::Ones(input_dim);
  } else {
    if (input_scales.size() != input_dim)
      throw Error("rbfard: " + std::to_string(input_scales.size()) + " input scales given, expected " +
                  std::to_string(input_dim));
    for (Index d = 0; d < input_dim; ++d)
      require_positive("rbfard", "input_scale[" + std::to_string(d) + "]", input_scales[d]);
    scales_ = input_scales;
  }
}

Eigen::VectorXd RbfArd::params() const {
  Eigen::VectorXd p(2 + dim_);
  p[0] = std::log(inverse_width_);
  p[1] = std::log(variance_);
  p.tail(dim_) = scales_.array().log();
  return p;
}

void RbfArd::set_params(const Eigen::VectorXd& p) {
  check_param_count("rbfard", p, 2 + dim_);
  const double iw = positive_from_log("rbfard", "inverse_width", p[0]);
  const double v = positive_from_log("rbfard", "variance", p[1]);
  Eigen::VectorXd s(dim_);
  for (Index d = 0; d < dim_; ++d)
    s[d] = positive_from_log("rbfard", "input_scale[" + std::to_string(d) + "]", p[2 + d]);
  inverse_width_ = iw;
  variance_ = v;
  scales_ = s;
}

std::vector<std::string> RbfArd::param_names() const {
  std::vector<std::string> n = {"rbfard.inverse_width", "rbfard.variance"};
  for (Index d = 0; d < dim_; ++d) n.push_back("rbfard.input_scale[" + std::to_string(d) + "]");
  return n;
}

Eigen::VectorXd RbfArd::weights() const { return inverse_width_ * scales_; }

void RbfArd::map_gradient(const Eigen::VectorXd& dw, double dvariance, double /*dalpha: no shape*/,
                          Eigen::Ref<Eigen::VectorXd> dparams) const {
  // w_d = inverse_width * s_d, so d/d log inverse_width = sum_d w_d dL/dw_d and
  // d/d log s_d = w_d dL/dw_d.
  const Eigen::VectorXd wdw = weights().cwiseProduct(dw);
  dparams[0] += wdw.sum();
  dparams[1] += variance_ * dvariance;
  dparams.tail(dim_) += wdw;
}

}  // namespace tclvm::covariance
