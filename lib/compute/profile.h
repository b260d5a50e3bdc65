#pragma once
// A stationary profile f of the scaled squared distance r2 = sum_d w[d] (x_d - x'_d)^2, for
// Backend::stationary_cross / stationary_contract. The formulas are kernels/profile.cl, one
// copy shared by the OpenCL and CPU backends; Kind's values are its TCLVM_PROFILE_* numbers.
namespace tclvm::compute {

struct Profile {
  enum class Kind : int { SquaredExponential = 0, Matern32 = 1, Matern52 = 2, RationalQuadratic = 3 };
  Kind kind = Kind::SquaredExponential;
  double alpha = 1;  // the rational quadratic's shape, > 0 (unused by the others)
};

}  // namespace tclvm::compute
