#pragma once
// The OpenCL platforms and devices of this machine, for `tclvm devices` and for the error
// messages of device selection. No OpenCL header is needed to use it.
#include <cstdint>
#include <string>
#include <vector>

namespace tclvm::compute {

struct DeviceInfo {
  int platform = 0, device = 0;  // indices as in "opencl:PLATFORM:DEVICE"
  std::string platform_name, platform_version;
  std::string device_name, device_type, device_version, driver_version;
  bool fp64 = false;  // cl_khr_fp64: required by every tclvm kernel
  unsigned compute_units = 0;
  std::uint64_t global_memory_bytes = 0, max_allocation_bytes = 0, local_memory_bytes = 0;
  std::string spec() const {
    return "opencl:" + std::to_string(platform) + ":" + std::to_string(device);
  }
};

// Every device of every platform. An ICD loader without platforms gives an empty list.
std::vector<DeviceInfo> list_opencl_devices();

// One line per device: "opencl:0:0  pthread-skylake... (CPU)  fp64 yes  2 compute units ...".
std::string format_device_list(const std::vector<DeviceInfo>& devices);

}  // namespace tclvm::compute
