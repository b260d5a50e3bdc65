#pragma once
// Mapping covariances by name, so a model file can rebuild its kernel:
// "sum(rbf,bias,white)" and any sum of rbf, bias, white, linear (or one of them alone).
#include <memory>
#include <string>

#include "covariance/covariance.h"

namespace tclvm::model {

// Parts at their default initial values (GPmat's: rbf inverse width 1 and variance 1,
// bias variance 1, white variance exp(-2), linear variance 1). Throws naming the part
// and the accepted names.
std::unique_ptr<covariance::Covariance> make_kernel(const std::string& spec, Eigen::Index q);

}  // namespace tclvm::model
