#pragma once
// kernels/profile.cl's formulas compiled as C++, so the CPU backend evaluates the same code
// the OpenCL device does (one copy of each formula).
#include <cmath>

namespace tclvm::compute::profile_cl {
using std::exp;
using std::log;
using std::pow;
using std::sqrt;
#include "../../../kernels/profile.cl"
}  // namespace tclvm::compute::profile_cl
