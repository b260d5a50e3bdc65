#include "compute/make_backend.h"

#include <cstdlib>

#include "compute/cpu/cpu_backend.h"
#include "util/error.h"

namespace tclvm::compute {

DefaultChoice default_backend_choice() {
  if (const char* env = std::getenv("TCLVM_DEVICE"); env && *env)
    return {env, "from the environment variable TCLVM_DEVICE"};
  return {"cpu", "the default backend"};
}

std::unique_ptr<Backend> make_backend(const std::string& spec) {
  const std::string s = spec.empty() ? default_backend_choice().spec : spec;
  if (s == "cpu") return std::make_unique<CpuBackend>();
  if (s == "opencl" || s.rfind("opencl:", 0) == 0)
    throw Error("device '" + s + "': the OpenCL backend is not in this build yet; use 'cpu'");
  throw Error("device '" + s + "': not a device spec; accepted: cpu, opencl, opencl:PLATFORM:DEVICE");
}

}  // namespace tclvm::compute
