// bench_terms, run as the README runs it (on the embedded generated gait, the CPU backend):
// it times the whole evaluation and its parts in rounds and prints what the whole spends
// beyond its parts and what one evaluation moves; a round count below one is refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "run_tclvm.h"

using Catch::Contains;
using tclvm::test::Run;

namespace {
Run run_bench_terms(const std::vector<std::string>& args) {
  return tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/bench_terms", args);
}
}  // namespace

TEST_CASE("bench_terms prints the parts, the rest of the whole and one evaluation's counts", "[cli][bench]") {
  const Run r = run_bench_terms({"--device", "cpu", "--iterations", "0", "--repeats", "3"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("cpu: one objective + gradient") && Contains("back-constraint (mlp)") &&
                        Contains("mapping") && Contains("dynamics"));
  // The counts of one whole evaluation (the CPU backend launches nothing).
  CHECK_THAT(r.out, Contains("buffers made, 0 launches"));
  // What the whole spends beyond its parts (median over rounds): the model's packing of the
  // gradient, small against the whole; a part counted twice or missed would be as large as it.
  const std::string out = r.out;
  std::smatch whole, rest;
  REQUIRE(std::regex_search(out, whole, std::regex(R"(one objective \+ gradient ([0-9.]+) ms)")));
  REQUIRE(std::regex_search(out, rest, std::regex(R"(rest\s+(-?[0-9.]+)\s)")));
  CHECK(std::abs(std::stod(rest[1])) < 0.5 * std::stod(whole[1]));
}

TEST_CASE("bench_terms refuses fewer than one round", "[cli][bench]") {
  const Run r = run_bench_terms({"--device", "cpu", "--iterations", "0", "--repeats", "0"});
  tclvm::test::check_refused(r, Contains("--repeats must be at least 1, not 0"));
}
