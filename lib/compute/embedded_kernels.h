#pragma once
// The OpenCL C sources of kernels/*.cl, embedded at build time (cmake/EmbedKernels.cmake).
#include <map>
#include <string>

namespace tclvm {
// file name ("covariance.cl") -> source text
const std::map<std::string, std::string>& embedded_kernel_sources();
}  // namespace tclvm
