#pragma once
// The backends a test runs on: the CPU reference always, and the OpenCL backend whenever an
// OpenCL device with cl_khr_fp64 exists. Each is created once per test binary and shared by
// every test case (PoCL compiles the program once per context, which costs seconds).
// Header-only: tests/support is built without lib/, and only binaries that link
// tclvm_compute include this.
//
// Set TCLVM_REQUIRE_OPENCL=1 (CI does) to make a missing OpenCL device a failure instead
// of a skip.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "compute/cpu/cpu_backend.h"
#include "compute/make_backend.h"
#include "support/skip.h"

namespace tclvm::test {

inline compute::Backend& cpu_backend() {
  static std::unique_ptr<compute::Backend> b = compute::make_backend("cpu");
  return *b;
}

// The CPU backend with its FITC row passes off (compute/cpu/fitc_passes.h): the FITC
// likelihood's unfused stages, the reference both backends' passes are tested against.
inline compute::Backend& unfused_cpu_backend() {
  static compute::CpuBackend b(compute::CpuFitcOptions{false, 256});
  return b;
}

// Null when there is no usable OpenCL device (the reason is in opencl_unavailable_reason()).
inline std::string& opencl_unavailable_reason() {
  static std::string reason;
  return reason;
}
inline compute::Backend* opencl_backend() {
  static std::unique_ptr<compute::Backend> b = [] {
    std::unique_ptr<compute::Backend> made;
    try {
      made = compute::make_backend("opencl");
    } catch (const std::exception& e) {
      opencl_unavailable_reason() = e.what();
      const char* req = std::getenv("TCLVM_REQUIRE_OPENCL");
      if (req && std::string(req) == "1") throw;
    }
    return made;
  }();
  return b.get();
}

// Every available backend, the CPU reference first.
inline std::vector<compute::Backend*> test_backends() {
  std::vector<compute::Backend*> v = {&cpu_backend()};
  if (compute::Backend* cl = opencl_backend()) v.push_back(cl);
  return v;
}

}  // namespace tclvm::test

// Use at the top of a test that runs only on OpenCL: skips it (CTest counts it as skipped)
// when there is no device; with TCLVM_REQUIRE_OPENCL=1 opencl_backend() throws instead.
#define TCLVM_REQUIRE_OPENCL_BACKEND(var)                                             \
  [[maybe_unused]] ::tclvm::compute::Backend* var = ::tclvm::test::opencl_backend();                  \
  if (!var) TCLVM_SKIP("no OpenCL device: " << ::tclvm::test::opencl_unavailable_reason())
