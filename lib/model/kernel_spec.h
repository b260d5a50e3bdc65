#pragma once
// The model's kernels by spec: "sum(rbf,bias,white)", "sum(product(rbf,periodic),white)",
// any spec of the registry's grammar (covariance/registry.h, covariance/spec.cpp). A model
// file records the spec and the parameters, so the same spec rebuilds it.
#include <memory>
#include <string>

#include "covariance/covariance.h"

namespace tclvm::model {

// The kernel on q-dimensional inputs at the registry's default initial values (GPmat's:
// rbf inverse width 1 and variance 1, bias variance 1, white variance exp(-2), linear
// variance 1). Throws naming the spec, the position and the accepted names.
std::unique_ptr<covariance::Covariance> make_kernel(const std::string& spec, Eigen::Index q);

}  // namespace tclvm::model
