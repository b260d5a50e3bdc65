#pragma once
// The benchmarks' backends: each row names a device that may not exist on this machine (no
// OpenCL platform, another device index), and a missing one is reported, not fatal.
#include <memory>
#include <string>

#include "compute/backend.h"

namespace tclvm::experiments {

// compute::make_backend(spec), or null with its message in `why` where it throws.
std::unique_ptr<compute::Backend> available_backend(const std::string& spec, std::string& why);

}  // namespace tclvm::experiments
