#pragma once
// The OpenCL device's double-precision FMA rate, measured now: the ceiling the fused FITC
// passes' GFLOP/s are held against (on PoCL the portable build's Eigen DGEMM is SSE2 code,
// while PoCL compiles kernels for the CPU's own vector units, AVX-512 here).
#include <string>

namespace tclvm::bench_fitc {

// GFLOP/s of a kernel of 16 independent double8 FMA chains per work-item, one work-item per
// compute unit, best of ten launches on device `spec` (as compute::make_backend takes it);
// 0 with `why` set when there is no such OpenCL device.
double opencl_fma_peak_gflops(const std::string& spec, std::string& why);

}  // namespace tclvm::bench_fitc
