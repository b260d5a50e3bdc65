#include "compute/make_backend.h"

#include <cstdlib>

#include "compute/cpu/cpu_backend.h"
#include "compute/devices.h"
#include "compute/opencl/opencl_backend.h"
#include "util/error.h"

namespace tclvm::compute {
namespace {
const char* kAccepted = "accepted: auto, cpu, opencl, opencl:PLATFORM:DEVICE (see `tclvm devices`)";

bool parse_index(const std::string& s, int& out) {
  if (s.empty() || s.size() > 4 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoi(s);
  return true;
}
}  // namespace

DefaultChoice default_backend_choice() {
  if (const char* env = std::getenv("TCLVM_DEVICE"); env && *env)
    return {env, "from the environment variable TCLVM_DEVICE"};
  // Which backend is faster depends on the machine, the build and the model (README,
  // Speed): each command times its model on both and keeps the faster (model/device_choice.h).
  return {"auto", "per model: the faster of cpu and the first fp64 OpenCL device, timed once and cached"};
}

std::string device_report() {
  const DefaultChoice def = default_backend_choice();
  std::string s = "cpu  Eigen, single thread (reference)";
  s += def.spec == "cpu" ? "  [default: " + def.reason + "]\n" : "\n";
  if (def.spec == "auto") s = "auto  [default: " + def.reason + "]\n" + s;
  const auto devices = list_opencl_devices();
  std::string listing = format_device_list(devices);
  // Mark the device the default resolves to: "opencl" is the first with fp64.
  std::string target = def.spec;
  if (target == "opencl")
    for (const auto& d : devices)
      if (d.fp64) {
        target = d.spec();
        break;
      }
  if (target.rfind("opencl:", 0) == 0) {
    const auto at = listing.find("  " + target + "  ");
    if (at != std::string::npos) {
      const auto eol = listing.find('\n', at);
      listing.insert(eol, "  [default: " + def.reason + "]");
    }
  }
  s += listing;
  if (def.spec != "cpu" && def.spec != "auto" && def.spec.rfind("opencl", 0) != 0)
    s += "default '" + def.spec + "' (" + def.reason + ") is not a valid device spec\n";
  return s;
}

DeviceSpec parse_device_spec(const std::string& s) {
  if (s == "cpu") return {DeviceSpec::Kind::Cpu};
  if (s == "auto") return {DeviceSpec::Kind::Auto};
  if (s == "opencl") return {DeviceSpec::Kind::OpenCl};
  if (s.rfind("opencl:", 0) == 0) {
    const std::string rest = s.substr(7);
    const auto colon = rest.find(':');
    DeviceSpec d{DeviceSpec::Kind::OpenClIndexed};
    if (colon == std::string::npos || !parse_index(rest.substr(0, colon), d.platform) ||
        !parse_index(rest.substr(colon + 1), d.device))
      throw Error("device '" + s + "': expected opencl:PLATFORM:DEVICE with two indices; " + kAccepted);
    return d;
  }
  throw Error("device '" + s + "': not a device spec; " + kAccepted);
}

std::unique_ptr<Backend> make_backend(const std::string& spec) {
  const DeviceSpec d = parse_device_spec(spec.empty() ? default_backend_choice().spec : spec);
  switch (d.kind) {
    // "auto" is decided per model once it is built (model/device_choice.h), which starts it
    // on the CPU backend; without a model to time, auto is the CPU backend.
    case DeviceSpec::Kind::Cpu:
    case DeviceSpec::Kind::Auto: return std::make_unique<CpuBackend>();
    case DeviceSpec::Kind::OpenCl: return std::make_unique<OpenClBackend>();
    case DeviceSpec::Kind::OpenClIndexed: return std::make_unique<OpenClBackend>(d.platform, d.device);
  }
  throw Error("device '" + spec + "': not a device spec; " + kAccepted);
}

}  // namespace tclvm::compute
