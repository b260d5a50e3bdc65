// bench_fitc holds the fused passes' rate against the OpenCL device's own FMA peak, measured
// in the same run (experiments/bench_fitc/device_peak.cpp): the line is printed and the share
// is a rate the device can reach (at most 100 %), so a FLOP count or a peak kernel that the
// compiler shortened would show.
#include <catch2/catch.hpp>

#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "run_tclvm.h"
#include "support/opencl_devices.h"

using Catch::Matchers::Contains;

TEST_CASE("bench_fitc prints the OpenCL device's FMA peak and the fused passes' share of it", "[cli][device]") {
  TCLVM_REQUIRE_FP64_OPENCL_DEVICE("no peak to measure");
  const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/bench_fitc",
                                          {"--device", "opencl", "--reps", "3", "--iterations", "0", "--no-scaling"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  std::smatch peak, share;
  REQUIRE(std::regex_search(r.out, peak, std::regex(R"(FMA peak \(16 independent double8 FMA chains per compute unit\) here now: ([0-9.]+) GFLOP/s)")));
  REQUIRE(std::regex_search(r.out, share, std::regex(R"(fastest: ([0-9.]+) GFLOP/s, ([0-9]+) % of the OpenCL device's FMA peak)")));
  CHECK(std::stod(peak[1]) > 0);
  CHECK(std::stod(share[1]) > 0);
  CHECK(std::stoi(share[2]) <= 100);
  CHECK_THAT(r.out, Contains("opencl:0:0 fused"));
}

// A median of no evaluations has no value: refused by name before anything is timed (it read
// past an empty vector).
TEST_CASE("bench_fitc refuses --reps below 1", "[cli]") {
  const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/bench_fitc",
                                          {"--device", "cpu", "--reps", "0", "--iterations", "0", "--no-scaling"});
  CHECK(r.status != 0);
  CHECK_THAT(r.err, Contains("--reps 0 must be at least 1"));
}

// Found by fuzzing: a misspelt device ran as "unavailable" and exited 0; negative iteration
// counts passed.
TEST_CASE("bench_fitc refuses a device that is not a spec and negative iteration counts", "[cli]") {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--device", "cpu,bogus"}, "--device: device 'bogus': not a device spec; accepted: auto, cpu, opencl"},
      {{"--device", "opencl:0:x"}, "--device: device 'opencl:0:x': expected opencl:PLATFORM:DEVICE with two indices"},
      {{"--device", "cpu", "--scaling-device", "gpu"}, "--scaling-device: device 'gpu': not a device spec"},
      {{"--device", "cpu", "--iterations", "-1"}, "--iterations -1 must be >= 0"},
      {{"--device", "cpu", "--scaling-iterations", "-1"}, "--scaling-iterations -1 must be >= 0"}};
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> args = flags;
    args.insert(args.end(), {"--reps", "1", "--no-scaling"});
    const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/bench_fitc", args);
    INFO(flags[1]);
    CHECK(r.status != 0);
    CHECK_THAT(r.err, Contains(message));
  }
}
