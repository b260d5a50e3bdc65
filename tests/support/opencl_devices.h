#pragma once
// Tests that need an OpenCL device with double precision but not a backend of their own
// (they run a program that makes one): whether there is one, and the skip when not.
#include "compute/devices.h"
#include "support/skip.h"

namespace tclvm::test {

inline bool has_fp64_opencl_device() {
  for (const auto& d : compute::list_opencl_devices())
    if (d.fp64) return true;
  return false;
}

}  // namespace tclvm::test

// Skips the test, saying `what` it then cannot do, when no OpenCL device has double
// precision; with TCLVM_REQUIRE_OPENCL=1 that is a failure instead.
#define TCLVM_REQUIRE_FP64_OPENCL_DEVICE(what)                                          \
  do {                                                                                  \
    if (!::tclvm::test::has_fp64_opencl_device()) {                                     \
      if (::tclvm::test::env_flag("TCLVM_REQUIRE_OPENCL")) FAIL("no OpenCL device with double precision"); \
      TCLVM_SKIP("no OpenCL device with double precision: " << what);                  \
    }                                                                                   \
  } while (false)
