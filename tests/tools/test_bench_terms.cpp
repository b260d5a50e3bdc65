// bench_terms, run as the README runs it (on the embedded generated gait, the CPU backend):
// it times the whole evaluation and its parts in rounds and prints what the whole spends
// beyond its parts and what one evaluation moves; a round count below one is refused.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>

using Catch::Contains;

namespace {
struct Run {
  int status;
  std::string out;
};
Run run_bench_terms(const std::string& args) {
  const std::string cmd = std::string(TCLVM_DRIVERS_DIR) + "/bench_terms " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
}  // namespace

TEST_CASE("bench_terms prints the parts, the rest of the whole and one evaluation's counts", "[cli][bench]") {
  const Run r = run_bench_terms("--device cpu --iterations 0 --repeats 3");
  INFO(r.out);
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
  const Run r = run_bench_terms("--device cpu --iterations 0 --repeats 0");
  CHECK(r.status == 1);
  CHECK_THAT(r.out, Contains("--repeats must be at least 1, not 0"));
}
