#include "compute/devices.h"

#include <cstdio>

#include "compute/opencl/cl_util.h"

namespace tclvm::compute {

std::vector<DeviceInfo> list_opencl_devices() {
  std::vector<DeviceInfo> out;
  const auto ps = cl::platforms();
  for (std::size_t p = 0; p < ps.size(); ++p) {
    const auto ds = cl::devices(ps[p]);
    for (std::size_t d = 0; d < ds.size(); ++d) {
      DeviceInfo i;
      i.platform = static_cast<int>(p);
      i.device = static_cast<int>(d);
      i.platform_name = cl::platform_string(ps[p], CL_PLATFORM_NAME);
      i.platform_version = cl::platform_string(ps[p], CL_PLATFORM_VERSION);
      i.device_name = cl::device_string(ds[d], CL_DEVICE_NAME);
      i.device_version = cl::device_string(ds[d], CL_DEVICE_VERSION);
      i.driver_version = cl::device_string(ds[d], CL_DRIVER_VERSION);
      const auto type = cl::device_value<cl_device_type>(ds[d], CL_DEVICE_TYPE);
      i.device_type = (type & CL_DEVICE_TYPE_CPU)           ? "CPU"
                      : (type & CL_DEVICE_TYPE_GPU)         ? "GPU"
                      : (type & CL_DEVICE_TYPE_ACCELERATOR) ? "accelerator"
                                                            : "other";
      i.fp64 = cl::has_fp64(ds[d]);
      i.compute_units = cl::device_value<cl_uint>(ds[d], CL_DEVICE_MAX_COMPUTE_UNITS);
      i.global_memory_bytes = cl::device_value<cl_ulong>(ds[d], CL_DEVICE_GLOBAL_MEM_SIZE);
      i.max_allocation_bytes = cl::device_value<cl_ulong>(ds[d], CL_DEVICE_MAX_MEM_ALLOC_SIZE);
      i.local_memory_bytes = cl::device_value<cl_ulong>(ds[d], CL_DEVICE_LOCAL_MEM_SIZE);
      out.push_back(std::move(i));
    }
  }
  return out;
}

std::string format_device_list(const std::vector<DeviceInfo>& devices) {
  if (devices.empty()) return "  (no OpenCL platform or device found)\n";
  std::string s;
  int last_platform = -1;
  char buf[512];
  for (const auto& d : devices) {
    if (d.platform != last_platform) {
      std::snprintf(buf, sizeof buf, "platform %d: %s (%s)\n", d.platform, d.platform_name.c_str(),
                    d.platform_version.c_str());
      s += buf;
      last_platform = d.platform;
    }
    std::snprintf(buf, sizeof buf,
                  "  %s  %s [%s]  fp64: %s  compute units: %u  memory: %.1f GiB (max buffer %.1f GiB)\n",
                  d.spec().c_str(), d.device_name.c_str(), d.device_type.c_str(),
                  d.fp64 ? "yes" : "NO (unusable)", d.compute_units,
                  d.global_memory_bytes / 1073741824.0, d.max_allocation_bytes / 1073741824.0);
    s += buf;
  }
  return s;
}

}  // namespace tclvm::compute
