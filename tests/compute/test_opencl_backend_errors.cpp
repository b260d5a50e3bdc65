// The OpenCL backend's own failure paths and its clean-up: a kernel source that does not
// compile, a kernel name the program lacks, a buffer the device cannot hold, host and
// device shapes that disagree, a matrix of another OpenCL context, a constructor that fails
// after making its context, and a destructor that releases every OpenCL object it made
// (checked through the OpenCL reference counts, which a missing release leaves raised).
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "compute/opencl/cl_util.h"
#include "compute/opencl/opencl_backend.h"
#include "support/backends.h"
#include "support/env.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm::compute;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;

namespace {

OpenClBackend& as_opencl(Backend* b) {
  auto* cl = dynamic_cast<OpenClBackend*>(b);
  REQUIRE(cl != nullptr);
  return *cl;
}

cl_uint context_references(cl_context c) {
  cl_uint n = 0;
  cl::check(clGetContextInfo(c, CL_CONTEXT_REFERENCE_COUNT, sizeof n, &n, nullptr), "clGetContextInfo");
  return n;
}

cl_uint buffer_references(cl_mem m) {
  cl_uint n = 0;
  cl::check(clGetMemObjectInfo(m, CL_MEM_REFERENCE_COUNT, sizeof n, &n, nullptr), "clGetMemObjectInfo");
  return n;
}

}  // namespace

TEST_CASE("a kernel source that does not compile is an error with the compiler's log", "[compute][opencl][errors]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(b);
  OpenClBackend& cl = as_opencl(b);
  const std::string broken =
      "#line 1 \"broken.cl\"\n"
      "__kernel void broken(__global double* x) { x[0] = tclvm_undeclared_name; }\n";
  CHECK_THROWS_WITH(cl::build_program(cl.context(), cl.device(), broken, "-cl-std=CL1.2"),
                    Contains("building kernels/*.cl failed (CL_BUILD_PROGRAM_FAILURE)") &&
                        Contains("compiler log:") && Contains("broken.cl:1") &&
                        Contains("tclvm_undeclared_name"));
  // Options the compiler refuses are named by their error code too.
  CHECK_THROWS_WITH(cl::build_program(cl.context(), cl.device(), "__kernel void k() {}", "-tclvm-no-such-option"),
                    Contains("(CL_INVALID_BUILD_OPTIONS)"));
  // The same helper builds a correct source, whose kernel then exists.
  cl_program p = cl::build_program(cl.context(), cl.device(),
                                   "__kernel void twice(__global double* x) { x[get_global_id(0)] *= 2; }",
                                   "-cl-std=CL1.2");
  cl_int err = CL_SUCCESS;
  cl_kernel k = clCreateKernel(p, "twice", &err);
  CHECK(err == CL_SUCCESS);
  if (k) clReleaseKernel(k);
  clReleaseProgram(p);
}

TEST_CASE("a kernel name the program lacks is an error naming it", "[compute][opencl][errors]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(b);
  CHECK_THROWS_WITH(as_opencl(b).kernel("tclvm_no_such_kernel"),
                    Contains("clCreateKernel tclvm_no_such_kernel") && Contains("CL_INVALID_KERNEL_NAME"));
  // The failure is not cached: a kernel that exists is still found afterwards.
  CHECK(as_opencl(b).kernel("tclvm_scale") != nullptr);
}

TEST_CASE("a matrix larger than the device can hold is an error naming shape and device", "[compute][opencl][errors]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(b);
  // 2^21 x 2^21 doubles = 32 TiB: beyond any device's largest buffer.
  CHECK_THROWS_WITH(b->allocate(Index(1) << 21, Index(1) << 21),
                    Contains("compute::allocate: cannot allocate 2097152x2097152 doubles on " + b->name()));
  CHECK_THROWS_WITH(b->allocate(-1, 3), Contains("compute::allocate: negative shape -1x3"));
  // The backend still works after the refusal.
  CHECK(b->download(b->upload(MatrixXd::Constant(2, 2, 3.0))).sum() == 12.0);
}

TEST_CASE("host and device shapes that disagree are errors on every backend", "[compute][errors]") {
  for (Backend* b : tclvm::test::test_backends()) {
    INFO(b->name());
    auto m = b->allocate(3, 3), v4 = b->allocate(4, 1), v3 = b->allocate(3, 1), sq = b->allocate(2, 2);
    auto r = b->allocate(3, 2);
    CHECK_THROWS_WITH(b->write(MatrixXd::Ones(2, 2), m),
                      Contains("compute::write") && Contains("host matrix is 2x2") && Contains("m is 3x3"));
    CHECK_THROWS_WITH(b->copy(m, sq), Contains("compute::copy") && Contains("src (3x3)") && Contains("dst (2x2)"));
    CHECK_THROWS_WITH(b->gemv(Transpose::No, 1, m, v4, 0, v3),
                      Contains("compute::gemv") && Contains("x is 4x1") && Contains("length 3"));
    CHECK_THROWS_WITH(b->gemv(Transpose::No, 1, m, v3, 0, v4),
                      Contains("compute::gemv") && Contains("y is 4x1") && Contains("length 3"));
    CHECK_THROWS_WITH(b->trsm_lower(Transpose::No, r, m), Contains("compute::trsm_lower") && Contains("not square"));
    CHECK_THROWS_WITH(b->trsm_lower(Transpose::No, sq, m),
                      Contains("compute::trsm_lower") && Contains("B is 3x3, expected 2 rows"));
    CHECK_THROWS_WITH(b->scale_columns(v4, m), Contains("compute::scale_columns") && Contains("v is 4x1"));
    CHECK_THROWS_WITH(b->scale_rows(v4, m), Contains("compute::scale_rows") && Contains("v is 4x1"));
    CHECK_THROWS_WITH(b->column_dots(m, m, v4), Contains("compute::column_dots") && Contains("out is 4x1"));
    CHECK_THROWS_WITH(b->column_dots(m, r, v3), Contains("compute::column_dots") && Contains("must have the same shape"));
    CHECK_THROWS_WITH(b->dot(m, r), Contains("compute::dot") && Contains("must have the same shape"));
    CHECK_THROWS_WITH(b->hadamard(m, r), Contains("compute::hadamard") && Contains("must have the same shape"));
    CHECK_THROWS_WITH(b->add_diagonal(1, r), Contains("compute::add_diagonal") && Contains("not square"));
    const Eigen::VectorXd w = Eigen::VectorXd::Ones(2);
    auto X = b->upload(MatrixXd::Random(3, 2)), G = b->allocate(3, 3), dX = b->allocate(2, 2);
    CHECK_THROWS_WITH(b->sqexp_contract(X, X, w, 1, G, &dX, nullptr, nullptr, nullptr),
                      Contains("compute::sqexp_contract") && Contains("dX is 2x2, expected 3x2"));
    Eigen::VectorXd dw = Eigen::VectorXd::Zero(5);
    CHECK_THROWS_WITH(b->sqexp_contract(X, X, w, 1, G, nullptr, nullptr, &dw, nullptr),
                      Contains("compute::sqexp_contract") && Contains("dw has 5 entries, expected 2"));
    CHECK_THROWS_WITH(b->sqexp_contract(X, X, w, 1, sq, nullptr, nullptr, nullptr, nullptr),
                      Contains("compute::sqexp_contract") && Contains("G is 2x2, expected 3x3"));
    DeviceMatrix empty;
    MatrixXd host;
    CHECK_THROWS_WITH(b->download(empty, host), Contains("compute::download") && Contains("empty"));
  }
}

TEST_CASE("a matrix of another OpenCL backend is refused by name", "[compute][opencl][errors]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(b);
  OpenClBackend other;  // a second context on the same device
  auto A = other.upload(MatrixXd::Ones(2, 2));
  CHECK_THROWS_WITH(b->scale(2, A), Contains("compute::scale") && Contains("another backend") &&
                                        Contains(other.name()));
}

TEST_CASE("a backend whose constructor fails after making its context is an error, and the next works",
          "[compute][opencl][errors]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(b);
  const auto missing = (tclvm::test::temp_dir("opencl-ctor") / "no-such-tuning.txt").string();
  {
    tclvm::test::ScopedEnv env("TCLVM_CLBLAST_TUNING");
    env.set(missing);
    // The tuning file is read after the context, queue and program exist.
    CHECK_THROWS_WITH(OpenClBackend(), Contains("no-such-tuning.txt") && Contains("cannot be read"));
  }
  OpenClBackend again;
  CHECK(again.download(again.upload(MatrixXd::Constant(3, 1, 2.0))).sum() == 6.0);
}

// PoCL drops the references its finished commands hold on a buffer and a context from a
// worker thread, a little after the call that released them returns (under load, later):
// a count is read until it reaches `want`, for at most 5 s, so a leak still fails.
template <class Count>
cl_uint settled_references(Count count, cl_uint want) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  cl_uint n = count();
  while (n != want && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    n = count();
  }
  return n;
}

TEST_CASE("destroying matrices and a backend releases every OpenCL object they made", "[compute][opencl]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(shared);
  cl_context context = nullptr;
  {
    OpenClBackend b;
    context = b.context();
    cl::check(clRetainContext(context), "clRetainContext");
    cl_mem mem = nullptr;
    {
      // tclvm's own kernels, the reduction scratch buffer and the weights buffer (CLBlast
      // routines are left out: CLBlast caches its programs per context, by design).
      auto X = b.upload(MatrixXd::Random(20, 3));
      auto K = b.allocate(20, 20);
      b.sqexp_cross(X, X, Eigen::VectorXd::Ones(3), 1.5, K);
      b.scale(2, K);
      CHECK(std::isfinite(b.sum(K)));
      mem = b.buffer(K, "test", "K");
      cl::check(clRetainMemObject(mem), "clRetainMemObject");
      CHECK(settled_references([&] { return buffer_references(mem); }, 2) == 2);  // K's storage and ours
      CHECK(context_references(context) > 2);
    }
    CHECK(settled_references([&] { return buffer_references(mem); }, 1) == 1);  // K released its buffer
    clReleaseMemObject(mem);
  }
  // Only our own reference is left: the backend released its queue, program, kernels,
  // scratch and weights buffers and the context itself.
  CHECK(settled_references([&] { return context_references(context); }, 1) == 1);
  clReleaseContext(context);
}
