// The figures driver's Figs. 4-5 on the embedded generated gait, as the README shows them:
// the hybrid model trained as `figures --figure 3` trains it (6 walks + 6 runs, 300
// iterations) and both simulations judged by every one of their criteria. It takes about
// 20-30 s (the training), in the default suite because these are the paper's claims and
// nothing smaller showed it: the tiny model of tests/experiments_figures met Fig. 4 while
// the figure's model missed its knee range (78 % of 80 %) and Fig. 5 its flight phase.
#include <catch2/catch.hpp>

#include <string>

#include "run_tclvm.h"
#include "support/paths.h"

using Catch::Contains;

TEST_CASE("figures --figure 3 on the generated gait: every Fig. 4 and Fig. 5 criterion holds", "[cli][figures]") {
  const auto out = tclvm::test::temp_dir("cli_figures").string();
  // Without TCLVM_DATA the driver trains on the embedded generated gait.
  const auto r = tclvm::test::run_program(
      "env", {"-u", "TCLVM_DATA", std::string(TCLVM_DRIVERS_DIR) + "/figures", "--figure", "3", "--device", "cpu",
              "--out", out});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("embedded generated gait"));
  // Six criteria for Fig. 4 and three for Fig. 5, each printed [ok] or [FAIL].
  long ok = 0;
  for (auto p = r.out.find("[ok]"); p != std::string::npos; p = r.out.find("[ok]", p + 1)) ++ok;
  CHECK(ok == 9);
  CHECK_THAT(r.out, !Contains("[FAIL]"));
  CHECK_THAT(r.out, Contains("Fig. 4 criteria hold, Fig. 5 criteria hold"));
}

// Fig. 3's "different subjects": three generated people of different body proportions and
// styles. With the style prior on the poses the style axis held them all at one point
// (runs - walks -0.3 to -0.8 within-activity SDs per subject); on the gait style (cadence and
// phase, the default for several subjects) every subject's runs lie well apart from its
// walks, on the same side. With that one style dimension the sampled run of Fig. 5 lost its
// flight phase (1 window of 6 ran); the poses' style prior on a fourth dimension (the default
// for several subjects) keeps it running on the data, which is required here. Fig. 4's knee
// range and stride, and Fig. 5's speed range, do not hold on several subjects (README) and
// are printed only.
TEST_CASE("figures --figure 3 --subjects 3: the style axis holds every subject's walks apart from its runs",
          "[cli][figures][subjects]") {
  const auto out = tclvm::test::temp_dir("cli_figures_subjects").string();
  const auto r = tclvm::test::run_program(
      "env", {"-u", "TCLVM_DATA", std::string(TCLVM_DRIVERS_DIR) + "/figures", "--figure", "3", "--subjects", "3",
              "--device", "cpu", "--out", out});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  long subjects = 0;
  for (auto p = r.out.find("  subject "); p != std::string::npos; p = r.out.find("  subject ", p + 1)) {
    const auto line = r.out.substr(p, r.out.find('\n', p) - p);
    const auto g = line.find(", gap ");
    REQUIRE(g != std::string::npos);
    INFO(line);
    CHECK(std::stod(line.substr(g + 6)) >= 5.0);
    ++subjects;
  }
  CHECK(subjects == 3);
  CHECK_THAT(r.out, Contains("and a style prior on the poses on latent dimension 4"));
  const auto fig5 = r.out.find("  fig5: ");
  REQUIRE(fig5 != std::string::npos);
  const std::string sampled = r.out.substr(fig5);
  CHECK_THAT(sampled, Contains("[ok] keeps running: 6 of 6 windows run with a flight phase"));
  CHECK_THAT(sampled, Contains("[ok] on the data"));
  CHECK_THAT(r.out.substr(0, fig5), Contains("[ok] on the data") && Contains("[ok] legs never frozen"));
}

TEST_CASE("figures --style names the accepted features", "[cli][figures]") {
  const auto out = tclvm::test::temp_dir("cli_figures_style").string();
  const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/figures",
                                          {"--figure", "3", "--style", "cos-phase", "--out", out});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("--style 'cos-phase' (accepted: pose, gait-style, or a comma-separated list of them)"));
}
