// tclvm devices --check under --device auto: before any training it says no choice is
// cached; after a training with --device auto it lists the choice that training made (the
// model's shape, the device and the timings), read from the cache file
// (model::cached_device_choices), the same line the cache holds.
#include <catch2/catch.hpp>

#include <filesystem>

#include "run_tclvm.h"
#include "support/env.h"
#include "support/opencl_devices.h"
#include "support/paths.h"
#include "support/text.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;

TEST_CASE("tclvm devices --check lists the choice a training with --device auto cached", "[cli][device]") {
  TCLVM_REQUIRE_FP64_OPENCL_DEVICE("auto has nothing to time or cache");
  const auto dir = tclvm::test::temp_dir("cli-devices");
  const std::string cache_home = (dir / "cache").string(), cache = cache_home + "/tclvm/device-choice.txt";
  tclvm::test::ScopedEnv xdg("XDG_CACHE_HOME"), device("TCLVM_DEVICE");
  xdg.set(cache_home);
  device.unset();  // the suite's TCLVM_DEVICE=cpu would make cpu the default

  const auto before = run_tclvm({"devices", "--check"});
  INFO(before.out << before.err);
  REQUIRE(before.status == 0);
  CHECK_THAT(before.out, Contains("default backend: auto") && Contains("no choice cached yet (" + cache + ")"));

  const std::string model = (dir / "m.tclvm").string();
  const auto train = run_tclvm({"train", "--iterations", "2", "-M", "10", "--device", "auto", "--out", model});
  INFO(train.out << train.err);
  REQUIRE(train.status == 0);
  CHECK_THAT(train.out, Contains("timed now; cached in " + cache));
  // The cache's one line: "<machine> <model shape>\t<device>\t<timings>".
  const std::string line = tclvm::test::read_all(cache);
  const auto space = line.find(' '), tab1 = line.find('\t'), tab2 = line.find('\t', tab1 + 1);
  REQUIRE(tab2 != std::string::npos);
  const std::string shape = line.substr(space + 1, tab1 - space - 1), spec = line.substr(tab1 + 1, tab2 - tab1 - 1);
  std::string timings = line.substr(tab2 + 1);
  while (!timings.empty() && timings.back() == '\n') timings.pop_back();
  CHECK_THAT(shape, Contains("N945 D59 q3 fitc M10t"));
  CHECK_THAT(train.out, Contains("device: auto: " + spec));

  const auto after = run_tclvm({"devices", "--check"});
  INFO(after.out << after.err);
  REQUIRE(after.status == 0);
  CHECK_THAT(after.out, Contains("choices cached in " + cache + " (model shape -> device, timings):\n  " + shape +
                                 " -> " + spec + " " + timings + "\n"));
  CHECK_THAT(after.out, !Contains("no choice cached yet"));
  std::filesystem::remove_all(dir);
}
