#include "compute/make_backend.h"

#include <cstdlib>

#include "compute/cpu/cpu_backend.h"
#include "compute/opencl/opencl_backend.h"
#include "util/error.h"

namespace tclvm::compute {
namespace {
const char* kAccepted = "accepted: cpu, opencl, opencl:PLATFORM:DEVICE (see `tclvm devices`)";

bool parse_index(const std::string& s, int& out) {
  if (s.empty() || s.size() > 4 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoi(s);
  return true;
}
}  // namespace

DefaultChoice default_backend_choice() {
  if (const char* env = std::getenv("TCLVM_DEVICE"); env && *env)
    return {env, "from the environment variable TCLVM_DEVICE"};
  return {"cpu", "the default backend"};
}

std::unique_ptr<Backend> make_backend(const std::string& spec) {
  const std::string s = spec.empty() ? default_backend_choice().spec : spec;
  if (s == "cpu") return std::make_unique<CpuBackend>();
  if (s == "opencl") return std::make_unique<OpenClBackend>();
  if (s.rfind("opencl:", 0) == 0) {
    const std::string rest = s.substr(7);
    const auto colon = rest.find(':');
    int p = -1, d = -1;
    if (colon == std::string::npos || !parse_index(rest.substr(0, colon), p) ||
        !parse_index(rest.substr(colon + 1), d))
      throw Error("device '" + s + "': expected opencl:PLATFORM:DEVICE with two indices; " + kAccepted);
    return std::make_unique<OpenClBackend>(p, d);
  }
  throw Error("device '" + s + "': not a device spec; " + kAccepted);
}

}  // namespace tclvm::compute
