#pragma once
// Choosing a backend from a user's spec (--device, TCLVM_DEVICE).
#include <memory>
#include <string>

#include "compute/backend.h"

namespace tclvm::compute {

// spec: "cpu" | "opencl" (first device with cl_khr_fp64) | "opencl:PLATFORM:DEVICE" |
// "" (the default: $TCLVM_DEVICE when set, else default_backend_spec()).
// Throws tclvm::Error naming the spec and what is accepted/available.
std::unique_ptr<Backend> make_backend(const std::string& spec = "");

// The spec "" resolves to, and why ("TCLVM_DEVICE", or the benchmark-based default).
struct DefaultChoice {
  std::string spec;
  std::string reason;
};
DefaultChoice default_backend_choice();

// What `tclvm devices` prints: the CPU backend, every OpenCL platform and device (double
// precision, compute units, memory), and which spec the default resolves to and why.
std::string device_report();

}  // namespace tclvm::compute
