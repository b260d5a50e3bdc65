#pragma once

namespace tclvm::util {

// The cache sizes Eigen's products block by, fixed (see the .cpp): L1 sets the panels of a
// sum; L2 and L3 only how rows and columns are split.
constexpr long kEigenBlockingL1 = 32 * 1024, kEigenBlockingL2 = 512 * 1024, kEigenBlockingL3 = 16 * 1024 * 1024;

// Sets Eigen's cache sizes to fixed values, once per program (it also runs at load time,
// before any thread): every matrix product then sums in the same panels on every CPU.
// Each compute backend calls it on construction, so whatever computes links it.
void fix_eigen_blocking();

}  // namespace tclvm::util
