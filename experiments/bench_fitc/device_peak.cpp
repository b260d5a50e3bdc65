#include "bench_fitc/device_peak.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "compute/make_backend.h"
#include "compute/opencl/cl_util.h"
#include "compute/opencl/opencl_backend.h"
#include "util/error.h"

namespace tclvm::bench_fitc {
namespace {

constexpr int kChains = 16;        // independent FMA chains: enough to hide the FMA latency
constexpr int kIterations = 1 << 20;  // per chain and launch: 2.7e8 FLOP per work-item

// a_i = a_i * b + c, kChains chains of double8 each, kIterations times; the sum is stored so
// that no chain can be dropped.
const char* kSource = R"(
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
__kernel void tclvm_fma_peak(const int n, const double b, const double c, __global double* out) {
  double8 a[16];
  for (int i = 0; i < 16; ++i) a[i] = (double8)(get_global_id(0) + i);
  for (int k = 0; k < n; ++k)
#pragma unroll
    for (int i = 0; i < 16; ++i) a[i] = fma(a[i], b, c);
  double8 s = 0;
  for (int i = 0; i < 16; ++i) s += a[i];
  out[get_global_id(0)] = s.s0 + s.s1 + s.s2 + s.s3 + s.s4 + s.s5 + s.s6 + s.s7;
}
)";

}  // namespace

double opencl_fma_peak_gflops(const std::string& spec, std::string& why) {
  std::unique_ptr<compute::Backend> b;
  try {
    b = compute::make_backend(spec);
  } catch (const Error& e) {
    why = e.what();
    return 0;
  }
  auto* cl = dynamic_cast<compute::OpenClBackend*>(b.get());
  if (!cl) {
    why = spec + " is not an OpenCL device";
    return 0;
  }
  namespace ocl = compute::cl;
  struct Held {  // released however this returns
    cl_program program = nullptr;
    cl_kernel kernel = nullptr;
    cl_mem out = nullptr;
    ~Held() {
      if (out) clReleaseMemObject(out);
      if (kernel) clReleaseKernel(kernel);
      if (program) clReleaseProgram(program);
    }
  } h;
  h.program = ocl::build_program(cl->context(), cl->device(), kSource, "-cl-std=CL1.2");
  cl_int err = CL_SUCCESS;
  h.kernel = clCreateKernel(h.program, "tclvm_fma_peak", &err);
  ocl::check(err, "clCreateKernel tclvm_fma_peak");
  const std::size_t items = static_cast<std::size_t>(cl->compute_units()), local = 1;
  h.out = clCreateBuffer(cl->context(), CL_MEM_WRITE_ONLY, items * sizeof(double), nullptr, &err);
  ocl::check(err, "clCreateBuffer (fma peak)");
  ocl::set_args(h.kernel, static_cast<cl_int>(kIterations), 0.999999, 1e-7, h.out);
  double best = 1e300;
  // The best of ten after one that only wakes the device's threads: on a shared host a
  // launch may find one core taken (about half the rate).
  for (int rep = 0; rep < 11; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    ocl::check(clEnqueueNDRangeKernel(cl->queue(), h.kernel, 1, nullptr, &items, &local, 0, nullptr, nullptr),
               "clEnqueueNDRangeKernel (fma peak)");
    ocl::check(clFinish(cl->queue()), "clFinish");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rep > 0) best = std::min(best, s);
  }
  return 2.0 * 8 * kChains * static_cast<double>(kIterations) * static_cast<double>(items) / best / 1e9;
}

}  // namespace tclvm::bench_fitc
