#pragma once
// Choosing a backend from a user's spec (--device, TCLVM_DEVICE).
#include <memory>
#include <string>

#include "compute/backend.h"

namespace tclvm::compute {

// spec: "auto" | "cpu" | "opencl" (first device with cl_khr_fp64) | "opencl:PLATFORM:DEVICE" |
// "" (the default: $TCLVM_DEVICE when set, else "auto"). "auto" gives the CPU backend: the
// choice is made per model by model::place_on_fastest_device once the model is built.
// Throws tclvm::Error naming the spec and what is accepted/available.
std::unique_ptr<Backend> make_backend(const std::string& spec = "");

// A non-empty spec read without opening anything (what make_backend would make), so that a
// command can refuse a misspelt device before its work: one grammar, here.
struct DeviceSpec {
  enum class Kind { Cpu, Auto, OpenCl, OpenClIndexed } kind = Kind::Auto;
  int platform = -1, device = -1;  // OpenClIndexed only
};
// Throws tclvm::Error naming the spec and what is accepted.
DeviceSpec parse_device_spec(const std::string& spec);

// The help text of every --device flag.
inline constexpr const char* kDeviceFlagHelp =
    "auto | cpu | opencl | opencl:PLATFORM:DEVICE (default $TCLVM_DEVICE, else auto: the faster backend for this "
    "model, timed once and cached)";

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
