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

// A program built from `source` for device d with the compiler options; a failed build
// throws tclvm::Error with the error code and the compiler's log (and leaks no program).
cl_program build_program(cl_context context, cl_device_id d, const std::string& source,
                         const std::string& options);

// Kernel arguments: values by type, local memory by size (set_args(k, a0, a1, ...)).
struct LocalBytes {
  std::size_t bytes;
};
inline void set_arg(cl_kernel k, cl_uint i, const LocalBytes& l) {
  check(clSetKernelArg(k, i, l.bytes, nullptr), "clSetKernelArg (local)");
}
template <class T>
void set_arg(cl_kernel k, cl_uint i, const T& v) {
  check(clSetKernelArg(k, i, sizeof(T), &v), "clSetKernelArg");
}
template <class... A>
void set_args(cl_kernel k, const A&... a) {
  cl_uint i = 0;
  (set_arg(k, i++, a), ...);
}

}  // namespace tclvm::compute::cl
