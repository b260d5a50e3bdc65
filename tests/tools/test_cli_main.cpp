// The tclvm entry point and the flags every computing program shares: --version, a
// mistyped command's suggestion, and one --device flag (same name, same specs) everywhere.
#include <catch2/catch.hpp>

#include <string>

#include "run_tclvm.h"
#include "support/paths.h"

using tclvm::test::run_tclvm;
using Catch::Contains;

TEST_CASE("tclvm --version names the version and the kind of build", "[cli]") {
  const auto v = run_tclvm({"--version"});
  CHECK(v.status == 0);
  CHECK_THAT(v.out, Contains("tclvm 0.") && Contains("build"));
  CHECK_THAT(run_tclvm({"--help"}).out, Contains("--version"));
}

TEST_CASE("a mistyped command suggests the nearest one", "[cli]") {
  const auto typo = run_tclvm({"trian"});
  CHECK(typo.status == 2);
  CHECK_THAT(typo.err, Contains("unknown command 'trian'; did you mean 'train'?"));
  CHECK_THAT(run_tclvm({"simualte"}).err, Contains("did you mean 'simulate'?"));
  CHECK_THAT(run_tclvm({"dev"}).err, Contains("did you mean 'devices'?"));
  CHECK_THAT(run_tclvm({"exprot"}).err, Contains("did you mean 'export'?"));
  const auto far = run_tclvm({"frobnicate"});
  CHECK(far.status == 2);
  CHECK_THAT(far.err, Contains("unknown command 'frobnicate'") && !Contains("did you mean"));
  CHECK_THAT(far.err, Contains("commands:"));
}

TEST_CASE("every computing command takes --device and refuses a spec that is not one", "[cli]") {
  for (const char* cmd : {"train", "simulate", "reconstruct"}) {
    INFO(cmd);
    CHECK_THAT(run_tclvm({cmd, "--help"}).out, Contains("--device") && !Contains("--backend"));
  }
  const auto out = (tclvm::test::temp_dir("cli_device") / "m.tclvm").string();
  const auto bad = run_tclvm({"train", "--device", "gpu", "--iterations", "1", "--out", out});
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Contains("device 'gpu'") && Contains("cpu, opencl, opencl:PLATFORM:DEVICE"));
}

TEST_CASE("every experiment driver takes --device, none --backend(s) or --devices", "[cli]") {
  for (const char* driver : {"missing_data", "crossval", "inducing_sweep", "figures", "bench_fitc", "bench_terms", "bench_covariance"}) {
    INFO(driver);
    const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/" + driver, {"--help"});
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Contains("--device ") && !Contains("--backend") && !Contains("--devices"));
  }
}

TEST_CASE("missing_data refuses two ways of choosing the starts at once", "[cli]") {
  const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/missing_data",
                                          {"--method", "gplvm", "--point-starts", "3", "--dynamics-starts"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("--point-starts 3 and --dynamics-starts choose the starts two ways"));
}

TEST_CASE("missing_data and crossval name the accepted ways of choosing the dynamics", "[cli]") {
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs{
      {"missing_data", {"--method", "gplvm", "--dynamics-choice", "posterior"}},
      {"crossval", {"--dynamics-choice", "posterior"}}};
  for (const auto& [driver, args] : runs) {
    INFO(driver);
    const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/" + driver, args);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains("--dynamics-choice 'posterior': accepted evidence, validation"));
  }
}
