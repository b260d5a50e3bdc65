#pragma once
// Small helpers over the OpenCL C API: error codes with names, info queries.
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include <string>
#include <vector>

namespace tclvm::compute::cl {

const char* error_name(cl_int code);
// Throws tclvm::Error("OpenCL <what> failed: CL_... (code)") unless code is CL_SUCCESS.
void check(cl_int code, const char* what);

std::vector<cl_platform_id> platforms();  // empty when the ICD loader finds none
std::vector<cl_device_id> devices(cl_platform_id p);
std::string platform_string(cl_platform_id p, cl_platform_info what);
std::string device_string(cl_device_id d, cl_device_info what);
template <class T>
T device_value(cl_device_id d, cl_device_info what) {
  T v{};
  check(clGetDeviceInfo(d, what, sizeof v, &v, nullptr), "clGetDeviceInfo");
  return v;
}
bool has_fp64(cl_device_id d);

}  // namespace tclvm::compute::cl
