// The OpenCL helpers' error messages and the CLBlast tuning-file reader
// ($TCLVM_CLBLAST_TUNING): what a user sees when a call fails or a file is malformed.
#include <catch2/catch.hpp>

#include <fstream>

#include "compute/opencl/cl_util.h"
#include "compute/opencl/tuning.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::compute;
using Catch::Matchers::Contains;

TEST_CASE("a failed OpenCL call names the call, the error and its code", "[compute][opencl][errors]") {
  CHECK_NOTHROW(cl::check(CL_SUCCESS, "clFinish"));
  CHECK_THROWS_WITH(cl::check(CL_INVALID_VALUE, "clEnqueueReadBuffer"),
                    Contains("OpenCL clEnqueueReadBuffer failed: CL_INVALID_VALUE (-30)"));
  CHECK_THROWS_WITH(cl::check(CL_OUT_OF_RESOURCES, "clEnqueueNDRangeKernel"), Contains("CL_OUT_OF_RESOURCES (-5)"));
  CHECK_THROWS_WITH(cl::check(CL_BUILD_PROGRAM_FAILURE, "clBuildProgram"), Contains("CL_BUILD_PROGRAM_FAILURE (-11)"));
  CHECK_THROWS_WITH(cl::check(-1001, "clGetPlatformIDs"), Contains("no OpenCL platform installed"));
  CHECK_THROWS_WITH(cl::check(-9999, "clFoo"), Contains("unknown OpenCL error (-9999)"));
  // Every named code maps to its own macro name.
  for (cl_int c : {CL_DEVICE_NOT_FOUND, CL_MEM_OBJECT_ALLOCATION_FAILURE, CL_OUT_OF_HOST_MEMORY, CL_INVALID_KERNEL_ARGS,
                   CL_INVALID_WORK_GROUP_SIZE, CL_INVALID_GLOBAL_WORK_SIZE, CL_INVALID_OPERATION})
    CHECK(std::string(cl::error_name(c)).rfind("CL_", 0) == 0);
  CHECK(std::string(cl::error_name(CL_INVALID_KERNEL_ARGS)) == "CL_INVALID_KERNEL_ARGS");
  // The codes of a failed program build (OpenClBackend's constructor).
  CHECK(std::string(cl::error_name(CL_INVALID_BUILD_OPTIONS)) == "CL_INVALID_BUILD_OPTIONS");
  CHECK(std::string(cl::error_name(CL_INVALID_BINARY)) == "CL_INVALID_BINARY");
}

namespace {
std::string write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST_CASE("CLBlast tuning file: rows, comments and blank lines", "[compute][tuning]") {
  const auto dir = test::temp_dir("tuning");
  const std::string f = write(dir, "ok.txt",
                              "# tuned on PoCL\n"
                              "\n"
                              "pthread  Xgemm  64  GEMMK=0 KWG=32   # trailing comment\n"
                              "*        Xgemv  32\n");
  const auto rows = read_tuning_file(f);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].device_match == "pthread");
  CHECK(rows[0].kernel == "Xgemm");
  CHECK(rows[0].precision == 64);
  CHECK(rows[0].parameters == std::map<std::string, std::size_t>{{"GEMMK", 0}, {"KWG", 32}});
  CHECK(rows[0].origin == f + ":3");
  CHECK(rows[1].device_match == "*");
  CHECK(rows[1].precision == 32);
  CHECK(rows[1].parameters.empty());
  CHECK(rows[1].origin == f + ":4");
  // The built-in table always has a default row for the kernels tclvm calls.
  bool default_gemm = false;
  for (const auto& r : builtin_tuning_table()) default_gemm |= r.device_match == "*" && r.kernel == "Xgemm";
  CHECK(default_gemm);
}

TEST_CASE("CLBlast tuning file: each malformed row names the file, the line and the fault", "[compute][tuning]") {
  const auto dir = test::temp_dir("tuning-bad");
  CHECK_THROWS_WITH(read_tuning_file((dir / "missing.txt").string()),
                    Contains("missing.txt") && Contains("TCLVM_CLBLAST_TUNING") && Contains("cannot be read"));
  CHECK_THROWS_WITH(read_tuning_file(write(dir, "short.txt", "# header\npthread Xgemm\n")),
                    Contains("short.txt:2:") && Contains("expected '<device substring> <kernel> <32|64>"));
  CHECK_THROWS_WITH(read_tuning_file(write(dir, "prec.txt", "pthread Xgemm 16 KWG=32\n")),
                    Contains("prec.txt:1:") && Contains("precision must be 32 or 64, got '16'"));
  for (const char* kv : {"KWG", "=32", "KWG="})
    CHECK_THROWS_WITH(read_tuning_file(write(dir, "kv.txt", std::string("pthread Xgemm 64 ") + kv + "\n")),
                      Contains("kv.txt:1:") && Contains("expected NAME=VALUE, got '" + std::string(kv) + "'"));
  CHECK_THROWS_WITH(read_tuning_file(write(dir, "neg.txt", "pthread Xgemm 64 KWG=-4\n")),
                    Contains("neg.txt:1:") && Contains("value of KWG must be a non-negative integer, got '-4'"));
}
