#include "util/eigen_blocking.h"

#include <Eigen/Core>
#include <mutex>

namespace tclvm::util {

// Eigen reads the caches' sizes from CPUID, and a product's inner dimension is cut into
// panels of kc = f(L1) (GeneralBlockPanelKernel.h, evaluateProductBlockingSizesHeuristic;
// the triangular solves block the same way). A sum over thousands of data rows is then added
// in panels whose length depends on the CPU that runs it, and so are its last bits, the path
// of a training and its Table 1 digits: on the same portable binary the CPU backend trained
// Table 1's q = 3 model to objective 42885.4 on an AVX2 AMD EPYC (32 KiB L1d) and to 42856.7
// on an AVX-512 one (48 KiB). Only the L1 size moves a sum's panels in a single-threaded
// product (L2 and L3 set how rows and columns are split, which adds nothing in another
// order); they are fixed too, at common values, so that no CPU's figure is read at all.
void fix_eigen_blocking() {
  static std::once_flag once;
  std::call_once(once, [] { Eigen::setCpuCacheSizes(kEigenBlockingL1, kEigenBlockingL2, kEigenBlockingL3); });
}

namespace {
// Before main, so before any thread multiplies: fix_eigen_blocking's callers only make
// sure this translation unit is linked.
const bool fixed_at_load = (fix_eigen_blocking(), true);
}  // namespace

}  // namespace tclvm::util
