// The inducing-point sweep reports the authors' procedure (Table 1's), not only the
// variants: a tiny sweep on the embedded gait writes authors and per-frame rows for every M,
// test and validation alike, and --select-by must name one of the reconstructions run.
#include <catch2/catch.hpp>

#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "run_tclvm.h"
#include "support/paths.h"
#include "support/text.h"

using Catch::Contains;

namespace {
std::string sweep() { return std::string(TCLVM_DRIVERS_DIR) + "/inducing_sweep"; }
}  // namespace

TEST_CASE("inducing_sweep: authors' and per-frame rows for every M, and M selected by the authors' error",
          "[cli][inducing_sweep]") {
  const auto out = tclvm::test::temp_dir("cli_inducing_sweep");
  const auto r = tclvm::test::run_program(
      "env", {"-u", "TCLVM_DATA", sweep(), "--inducing-list", "10,20", "--iterations", "15", "--reconstruction-iterations",
              "10", "--select-m", "--validation-trials", "1", "--device", "cpu", "--no-plots", "--out", out.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("validation error, authors reconstruction)"));
  std::set<std::tuple<std::string, std::string, std::string>> rows;  // split, M, reconstruction
  const auto lines = tclvm::test::lines(tclvm::test::read_all(out / "inducing_sweep.csv"));
  REQUIRE(lines.size() == 1 + 2 * 2 * 2);  // header + {validation, test} x {10, 20} x {authors, per-frame}
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::stringstream ss(lines[i]);
    std::string split, q, M, recon;
    std::getline(ss, split, ','), std::getline(ss, q, ','), std::getline(ss, M, ','), std::getline(ss, recon, ',');
    rows.insert({split, M, recon});
  }
  for (const char* split : {"validation", "test"})
    for (const char* M : {"10", "20"})
      for (const char* recon : {"authors", "per-frame"}) CHECK(rows.count({split, M, recon}) == 1);
}

TEST_CASE("inducing_sweep: --select-by must be one of --reconstruction, and a bad procedure is named",
          "[cli][inducing_sweep]") {
  const auto out = tclvm::test::temp_dir("cli_inducing_sweep_flags").string();
  auto r = tclvm::test::run_program(sweep(), {"--select-m", "--select-by", "sequence", "--out", out});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("--select-by sequence: accepted values are those of --reconstruction (authors,per-frame)"));
  r = tclvm::test::run_program(sweep(), {"--reconstruction", "authors,perframe", "--out", out});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("'perframe' is not one of authors, per-frame, sequence, all"));
}
