// Backend::stationary_*: the squared exponential keeps its fused kernels (sqexp_*), every
// other profile goes to the backend's profile_* (kernels/stationary.cl, or the CPU loops).
#include <cmath>

#include "compute/backend.h"
#include "compute/checks.h"

namespace tclvm::compute {
namespace {
void check_profile(const char* op, const Profile& p) {
  if (p.kind == Profile::Kind::RationalQuadratic && (!std::isfinite(p.alpha) || p.alpha <= 0))
    shape_error(op, "the rational quadratic's alpha must be positive and finite, got " + std::to_string(p.alpha));
}
}  // namespace

void Backend::stationary_cross(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                               const Eigen::VectorXd& w, double variance, DeviceMatrix& K) {
  if (p.kind == Profile::Kind::SquaredExponential) return sqexp_cross(X, Z, w, variance, K);
  check_profile("stationary_cross", p);
  profile_cross(p, X, Z, w, variance, K);
}

void Backend::stationary_contract(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                                  const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                                  DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw, double* dvariance,
                                  double* dalpha) {
  if (p.kind == Profile::Kind::SquaredExponential) return sqexp_contract(X, Z, w, variance, G, dX, dZ, dw, dvariance);
  check_profile("stationary_contract", p);
  profile_contract(p, X, Z, w, variance, G, dX, dZ, dw, dvariance, dalpha);
}

}  // namespace tclvm::compute
