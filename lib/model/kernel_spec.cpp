#include "model/kernel_spec.h"

#include "covariance/registry.h"

namespace tclvm::model {

std::unique_ptr<covariance::Covariance> make_kernel(const std::string& spec, Eigen::Index q) {
  return covariance::make_covariance(spec, q);
}

}  // namespace tclvm::model
