// Bad input gets a clear tclvm::Error naming the operation, the argument and the shapes;
// bad device specs name what exists.
#include <catch2/catch.hpp>

#include "compute/devices.h"
#include "support/backends.h"
#include "util/error.h"

using namespace tclvm::compute;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;

TEST_CASE("shape mismatches are errors naming operation, argument and shapes", "[compute][errors]") {
  for (Backend* b : tclvm::test::test_backends()) {
    INFO(b->name());
    auto A = b->upload(MatrixXd::Ones(3, 4)), B = b->upload(MatrixXd::Ones(5, 2));
    auto C = b->allocate(3, 2);
    CHECK_THROWS_WITH(b->gemm(Transpose::No, Transpose::No, 1, A, B, 0, C),
                      Contains("gemm") && Contains("3x4") && Contains("5x2"));
    CHECK_THROWS_WITH(b->axpy(1, A, B), Contains("axpy") && Contains("X (3x4)") && Contains("Y (5x2)"));
    CHECK_THROWS_WITH(b->syrk(Transpose::No, 1, A, 0, C), Contains("syrk") && Contains("C"));
    CHECK_THROWS_WITH(b->trace(A), Contains("trace") && Contains("not square"));
    auto K = b->allocate(3, 4);
    Eigen::VectorXd w = Eigen::VectorXd::Ones(4);
    CHECK_THROWS_WITH(b->sqexp_cross(A, B, w, 1, K), Contains("sqexp_cross") && Contains("columns"));
    CHECK_THROWS_WITH(b->sqexp_cross(A, A, Eigen::VectorXd::Ones(2), 1, K), Contains("w has 2"));
    CHECK_THROWS_WITH(b->sqexp_cross(A, A, w, -1, K), Contains("variance"));
    DeviceMatrix empty;
    CHECK_THROWS_WITH(b->scale(2, empty), Contains("empty"));
  }
  // A matrix of one backend given to another.
  if (Backend* cl = tclvm::test::opencl_backend()) {
    auto A = tclvm::test::cpu_backend().upload(MatrixXd::Ones(2, 2));
    CHECK_THROWS_WITH(cl->scale(2, A), Contains("another backend") && Contains("cpu"));
  }
}

TEST_CASE("device specs: missing or malformed devices are errors listing what exists", "[compute][errors]") {
  CHECK_THROWS_WITH(make_backend("gpu"), Contains("'gpu'") && Contains("cpu, opencl, opencl:PLATFORM:DEVICE"));
  CHECK_THROWS_WITH(make_backend("opencl:x:0"), Contains("opencl:PLATFORM:DEVICE"));
  const auto devices = list_opencl_devices();
  if (devices.empty()) {
    CHECK_THROWS_WITH(make_backend("opencl"), Contains("no OpenCL platform"));
    return;
  }
  CHECK_THROWS_WITH(make_backend("opencl:7:0"),
                    Contains("opencl:7:0") && Contains("does not exist") && Contains(devices[0].spec()));
  CHECK_THROWS_WITH(make_backend("opencl:0:9"), Contains("opencl:0:9") && Contains(devices[0].device_name));
  CHECK(format_device_list(devices).find(devices[0].device_name) != std::string::npos);
  CHECK(make_backend("cpu")->name() == "cpu");
}

TEST_CASE("device specs are read without opening a device, in the grammar make_backend takes", "[compute][errors]") {
  CHECK(parse_device_spec("cpu").kind == DeviceSpec::Kind::Cpu);
  CHECK(parse_device_spec("auto").kind == DeviceSpec::Kind::Auto);
  CHECK(parse_device_spec("opencl").kind == DeviceSpec::Kind::OpenCl);
  const DeviceSpec d = parse_device_spec("opencl:12:3");  // need not exist: nothing is opened
  CHECK(d.kind == DeviceSpec::Kind::OpenClIndexed);
  CHECK(d.platform == 12);
  CHECK(d.device == 3);
  for (const char* bad : {"", "gpu", "opencl:", "opencl:0", "opencl:0:", "opencl::1", "opencl:0:x", "opencl:-1:0",
                          "opencl:0:1:2", "opencl:99999:0", "CPU", " cpu"})
    CHECK_THROWS_WITH(parse_device_spec(bad), Contains("device '" + std::string(bad) + "'") && Contains("accepted"));
}

TEST_CASE("the device report lists every backend and marks the default", "[compute][devices]") {
  const std::string r = device_report();
  CHECK(r.find("cpu  Eigen") == 0);
  CHECK(r.find("[default: ") != std::string::npos);
  for (const auto& d : list_opencl_devices()) {
    CHECK(r.find(d.spec() + "  " + d.device_name) != std::string::npos);
    CHECK(r.find(d.fp64 ? "fp64: yes" : "fp64: NO") != std::string::npos);
  }
}
