#include "compute/opencl/cl_util.h"

#include "util/error.h"

namespace tclvm::compute::cl {

const char* error_name(cl_int code) {
  switch (code) {
#define TCLVM_CL_CASE(c) \
  case c:                \
    return #c;
    TCLVM_CL_CASE(CL_SUCCESS)
    TCLVM_CL_CASE(CL_DEVICE_NOT_FOUND)
    TCLVM_CL_CASE(CL_DEVICE_NOT_AVAILABLE)
    TCLVM_CL_CASE(CL_COMPILER_NOT_AVAILABLE)
    TCLVM_CL_CASE(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    TCLVM_CL_CASE(CL_OUT_OF_RESOURCES)
    TCLVM_CL_CASE(CL_OUT_OF_HOST_MEMORY)
    TCLVM_CL_CASE(CL_BUILD_PROGRAM_FAILURE)
    TCLVM_CL_CASE(CL_INVALID_VALUE)
    TCLVM_CL_CASE(CL_INVALID_PLATFORM)
    TCLVM_CL_CASE(CL_INVALID_DEVICE)
    TCLVM_CL_CASE(CL_INVALID_CONTEXT)
    TCLVM_CL_CASE(CL_INVALID_COMMAND_QUEUE)
    TCLVM_CL_CASE(CL_INVALID_MEM_OBJECT)
    TCLVM_CL_CASE(CL_INVALID_BUFFER_SIZE)
    TCLVM_CL_CASE(CL_INVALID_PROGRAM)
    TCLVM_CL_CASE(CL_INVALID_PROGRAM_EXECUTABLE)
    TCLVM_CL_CASE(CL_INVALID_BINARY)
    TCLVM_CL_CASE(CL_INVALID_BUILD_OPTIONS)
    TCLVM_CL_CASE(CL_INVALID_COMPILER_OPTIONS)
    TCLVM_CL_CASE(CL_INVALID_LINKER_OPTIONS)
    TCLVM_CL_CASE(CL_LINK_PROGRAM_FAILURE)
    TCLVM_CL_CASE(CL_INVALID_KERNEL_NAME)
    TCLVM_CL_CASE(CL_INVALID_KERNEL)
    TCLVM_CL_CASE(CL_INVALID_ARG_INDEX)
    TCLVM_CL_CASE(CL_INVALID_ARG_VALUE)
    TCLVM_CL_CASE(CL_INVALID_ARG_SIZE)
    TCLVM_CL_CASE(CL_INVALID_KERNEL_ARGS)
    TCLVM_CL_CASE(CL_INVALID_WORK_DIMENSION)
    TCLVM_CL_CASE(CL_INVALID_WORK_GROUP_SIZE)
    TCLVM_CL_CASE(CL_INVALID_WORK_ITEM_SIZE)
    TCLVM_CL_CASE(CL_INVALID_GLOBAL_OFFSET)
    TCLVM_CL_CASE(CL_INVALID_EVENT_WAIT_LIST)
    TCLVM_CL_CASE(CL_INVALID_OPERATION)
    TCLVM_CL_CASE(CL_INVALID_GLOBAL_WORK_SIZE)
#undef TCLVM_CL_CASE
    case -1001: return "CL_PLATFORM_NOT_FOUND_KHR (no OpenCL platform installed)";
    default: return "unknown OpenCL error";
  }
}

void check(cl_int code, const char* what) {
  if (code != CL_SUCCESS)
    throw Error(std::string("OpenCL ") + what + " failed: " + error_name(code) + " (" +
                std::to_string(code) + ")");
}

std::vector<cl_platform_id> platforms() {
  cl_uint n = 0;
  // An ICD loader without any platform answers CL_PLATFORM_NOT_FOUND_KHR: no platforms.
  if (clGetPlatformIDs(0, nullptr, &n) != CL_SUCCESS || n == 0) return {};
  std::vector<cl_platform_id> ids(n);
  check(clGetPlatformIDs(n, ids.data(), nullptr), "clGetPlatformIDs");
  return ids;
}

std::vector<cl_device_id> devices(cl_platform_id p) {
  cl_uint n = 0;
  if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &n) != CL_SUCCESS || n == 0) return {};
  std::vector<cl_device_id> ids(n);
  check(clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, n, ids.data(), nullptr), "clGetDeviceIDs");
  return ids;
}

namespace {
// An info string of a platform or device (clGetPlatformInfo / clGetDeviceInfo: the size
// first, then the text), without the terminating NUL and trailing blanks some drivers add.
template <class Get, class Id, class Info>
std::string info_string(Get get, const char* call, Id id, Info what) {
  size_t n = 0;
  check(get(id, what, 0, nullptr, &n), call);
  std::string s(n, '\0');
  check(get(id, what, n, s.data(), nullptr), call);
  while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

std::string platform_string(cl_platform_id p, cl_platform_info what) {
  return info_string(clGetPlatformInfo, "clGetPlatformInfo", p, what);
}

std::string device_string(cl_device_id d, cl_device_info what) {
  return info_string(clGetDeviceInfo, "clGetDeviceInfo", d, what);
}

bool has_fp64(cl_device_id d) {
  const std::string ext = " " + device_string(d, CL_DEVICE_EXTENSIONS) + " ";
  return ext.find(" cl_khr_fp64 ") != std::string::npos &&
         device_value<cl_device_fp_config>(d, CL_DEVICE_DOUBLE_FP_CONFIG) != 0;
}

cl_program build_program(cl_context context, cl_device_id d, const std::string& source,
                         const std::string& options) {
  const char* src = source.c_str();
  const std::size_t len = source.size();
  cl_int err = CL_SUCCESS;
  cl_program program = clCreateProgramWithSource(context, 1, &src, &len, &err);
  check(err, "clCreateProgramWithSource");
  err = clBuildProgram(program, 1, &d, options.c_str(), nullptr, nullptr);
  if (err == CL_SUCCESS) return program;
  std::size_t n = 0;
  std::string log;
  if (clGetProgramBuildInfo(program, d, CL_PROGRAM_BUILD_LOG, 0, nullptr, &n) == CL_SUCCESS && n > 0) {
    log.assign(n, '\0');
    if (clGetProgramBuildInfo(program, d, CL_PROGRAM_BUILD_LOG, n, log.data(), nullptr) != CL_SUCCESS) log.clear();
    while (!log.empty() && log.back() == '\0') log.pop_back();
  }
  clReleaseProgram(program);
  throw Error(std::string("OpenCL: building kernels/*.cl failed (") + error_name(err) + "); compiler log:\n" +
              (log.empty() ? "(the compiler gave no log)" : log));
}

}  // namespace tclvm::compute::cl
