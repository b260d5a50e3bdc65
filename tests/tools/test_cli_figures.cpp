// The figures driver's Figs. 4-5 on the embedded generated gait, as the README shows them:
// the hybrid model trained as `figures --figure 3` trains it (6 walks + 6 runs, 300
// iterations) and both simulations judged by every one of their criteria. It takes about
// 20-30 s (the training), in the default suite because these are the paper's claims and
// nothing smaller showed it: the tiny model of tests/experiments_figures met Fig. 4 while
// the figure's model missed its knee range (78 % of 80 %) and Fig. 5 its flight phase.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "run_tclvm.h"
#include "support/paths.h"

using Catch::Contains;

namespace {
// Six criteria for Fig. 4 and three for Fig. 5, each printed [ok] or [FAIL]: all [ok].
void check_every_criterion_holds(const std::string& out) {
  long ok = 0;
  for (auto p = out.find("[ok]"); p != std::string::npos; p = out.find("[ok]", p + 1)) ++ok;
  CHECK(ok == 9);
  CHECK_THAT(out, !Contains("[FAIL]"));
  CHECK_THAT(out, Contains("Fig. 4 criteria hold, Fig. 5 criteria hold"));
}

// figures --figure F on the CPU backend into `out` with `flags` (the data, subjects, style, a
// trained --model and --seed; without --data, and TCLVM_DATA unset, the embedded generated
// gait).
tclvm::test::Run figures(const char* figure, const std::string& out, const std::vector<std::string>& flags) {
  std::vector<std::string> args = {"-u", "TCLVM_DATA", std::string(TCLVM_DRIVERS_DIR) + "/figures", "--figure", figure,
                                   "--device", "cpu", "--out", out};
  args.insert(args.end(), flags.begin(), flags.end());
  return tclvm::test::run_program("env", args);
}

// Fig. 5 re-sampled at seeds 1-8 (--seeds) from the model trained in `out` (with the training
// flags `flags`: the data, subjects, style); Fig. 4, a mean simulation, must hold. Returns at
// how many seeds all three Fig. 5 criteria held, the driver's count checked against its
// per-seed lines.
long fig5_held_at_seeds(const std::string& out, const std::vector<std::string>& flags) {
  std::vector<std::string> args = {"--model", out + "/fig3_hybrid.tclvm", "--seeds", "1-8"};
  args.insert(args.end(), flags.begin(), flags.end());
  const auto s = figures("3", out + "/seeds", args);
  INFO(s.out << s.err);
  REQUIRE(s.status == 0);
  CHECK_THAT(s.out, Contains("Fig. 4 criteria hold,"));
  long lines = 0, held = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    const std::string line = "  fig5 seed " + std::to_string(seed) + ": ";
    lines += s.out.find(line) != std::string::npos;
    held += s.out.find(line + "hold") != std::string::npos;
  }
  CHECK(lines == 8);
  long count = -1;
  const auto at = s.out.find("Fig. 5 sampled at 8 seeds: every criterion held at ");
  REQUIRE(at != std::string::npos);
  REQUIRE(std::sscanf(s.out.c_str() + at, "Fig. 5 sampled at 8 seeds: every criterion held at %ld", &count) == 1);
  CHECK(count == held);
  return held;
}
}  // namespace

TEST_CASE("figures --figure 3 on the generated gait: every Fig. 4 and Fig. 5 criterion holds", "[cli][figures]") {
  const auto out = tclvm::test::temp_dir("cli_figures").string();
  // Without TCLVM_DATA the driver trains on the embedded generated gait.
  const auto r = figures("3", out, {});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("embedded generated gait"));
  check_every_criterion_holds(r.out);
}

// Fig. 3's "different subjects": three generated people of different body proportions and
// styles. With the style prior on the poses the style axis held them all at one point
// (runs - walks -0.3 to -0.8 within-activity SDs per subject); on the gait style (cadence and
// phase, the default for several subjects) every subject's runs lie well apart from its
// walks, on the same side. With that one style dimension the sampled run of Fig. 5 lost its
// flight phase (1 window of 6 ran); the poses' style prior on a fourth dimension (the default
// for several subjects) keeps it running. The subjects' trials go different ways (-73 to +71
// degrees), and in the protocol's world-frame vector the mapping averaged their steps: the
// walks came back at 0.7 of their speed and Fig. 4's late walk strode 73 % of a walk's, Fig.
// 5's speed varied 7 %. In the heading frame (the default for several subjects), with a
// learned scale per pose column and 20 neighbours, Fig. 4 (a mean simulation, the same at
// every seed) holds every criterion, which is required. Fig. 5 is a sampled run, and on this small
// model whether its speed varies by 15 % is the draw's: all three of its criteria held at 3
// of seeds 1-8 both when Eigen's blocking was a 32 KiB and a 48 KiB L1's (other seeds each
// time; util/eigen_blocking.h), so at least 3 of 8 are required, not the default seed's.
TEST_CASE("figures --figure 3 --subjects 3: one cylinder for every subject, Fig. 4, Fig. 5 at 3 of 8 seeds",
          "[cli][figures][subjects]") {
  const auto out = tclvm::test::temp_dir("cli_figures_subjects").string();
  const auto r = figures("3", out, {"--subjects", "3"});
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
  CHECK_THAT(r.out, Contains("poses in the heading frame"));
  CHECK(fig5_held_at_seeds(out, {"--subjects", "3"}) >= 3);
}

namespace {
// The same-foot contact gaps (right, left) printed on the model's measures line (the one
// of its lines that says "roughness").
std::pair<double, double> contact_gaps(const std::string& out, const std::string& kind) {
  std::string line;
  for (auto p = out.find("\n  " + kind + " "); p != std::string::npos && line.empty();
       p = out.find("\n  " + kind + " ", p + 1)) {
    const std::string l = out.substr(p + 1, out.find('\n', p + 1) - p - 1);
    if (l.find(" roughness ") != std::string::npos) line = l;
  }
  INFO(kind);
  const auto at = line.find("same-foot contact gap right");
  REQUIRE(at != std::string::npos);
  double right = -1, left = -1;
  REQUIRE(std::sscanf(line.c_str() + at, "same-foot contact gap right %lf left %lf", &right, &left) == 2);
  return {right, left};
}
}  // namespace

// Fig. 2 (c) and (f): "both models ensure that the transition points are proximal". The LL
// model's transitions (eq. 7) and the back-constrained one's (eq. 6, replacing the other
// similarities at the contacts) bring a walk's contacts onto the runs' of the same foot;
// the same models without transitions (b, e) leave them apart.
TEST_CASE("figures --figure 2 on the generated gait: the transition models put same-foot contacts together",
          "[cli][figures]") {
  const auto out = tclvm::test::temp_dir("cli_figures_fig2").string();
  const auto r = figures("2", out, {});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  for (const char* kind : {"ll-topology-transitions", "bc-topology-transitions"}) {
    INFO(kind);
    const auto [right, left] = contact_gaps(r.out, kind);
    CHECK(right < 0.05);
    CHECK(left < 0.05);
  }
  for (const char* kind : {"ll-topology", "bc-topology"}) {
    INFO(kind);
    const auto [right, left] = contact_gaps(r.out, kind);
    CHECK(right > 0.2);
    CHECK(left > 0.2);
  }
}

// Fig. 5's "different running styles and speeds" with the speed in the style prior (--style
// gait-speed,pose): the style axis orders the runs by their speed, and a sampled run varies
// its speed along it. On three generated subjects every criterion holds at the default seed
// and Fig. 5 at 7 of seeds 1-8 when measured (seed 7: one window without a flight phase),
// against 3 of 8 on the cadence alone; at least 6 are required.
TEST_CASE("figures --figure 3 --subjects 3 --style gait-speed,pose: runs ordered by speed, Fig. 5 at 6 of 8 seeds",
          "[cli][figures][subjects]") {
  const auto out = tclvm::test::temp_dir("cli_figures_speed").string();
  const std::vector<std::string> flags = {"--subjects", "3", "--style", "gait-speed,pose"};
  const auto r = figures("3", out, flags);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("hybrid's style prior on the gait style and speed"));
  const auto at = r.out.find("of the 6 runs: ");
  REQUIRE(at != std::string::npos);
  const auto corr = r.out.find("correlation with the trial's speed ", at);
  REQUIRE(corr != std::string::npos);
  CHECK(std::stod(r.out.substr(corr + 35)) > 0.7);  // 0.90 when measured; 0.09 on the cadence alone
  check_every_criterion_holds(r.out);
  CHECK(fig5_held_at_seeds(out, flags) >= 6);
}

// The same style prior on CMU-35 alone, whose ten runs span only 11.4-12.8 km/h: with the
// poses' style prior (the default) Fig. 5 varies its speed by 2-5 % at every seed; ordered by
// speed (correlation 0.98) it varied by 21-36 % on the data at 4 of seeds 1-8 when measured
// (2, 4, 6, 8; the others lost a flight phase), and Fig. 4 held. At least 3 of 8 are
// required.
TEST_CASE("figures --figure 3 --data CMU-35 --style gait-speed,pose: Fig. 5's speed varies on the data at 3 of 8 seeds",
          "[cli][figures][data]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const auto out = tclvm::test::temp_dir("cli_figures_cmu_speed").string();
  const std::vector<std::string> flags = {"--data", data.string(), "--style", "gait-speed,pose"};
  const auto r = figures("3", out, flags);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("CMU subject 35"));
  CHECK_THAT(r.out, Contains("Fig. 4 criteria hold,"));
  CHECK(fig5_held_at_seeds(out, flags) >= 3);
}

TEST_CASE("figures names the accepted values of its flags and refuses bad ones before training", "[cli][figures]") {
  const auto out = tclvm::test::temp_dir("cli_figures_flags").string();
  const std::string seeds = "expected a comma-separated list of integers or ranges A-B in [0, 1073741824], got ";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--style", "cos-phase"}, "--style 'cos-phase' (accepted: pose, gait-style, gait-speed, or a comma-separated list of them)"},
      {{"--pose-frame", "sideways"}, "--pose-frame: pose frame 'sideways' (accepted: world, heading)"},
      {{"--seeds", "8-1"}, "--seeds 8-1: " + seeds + "'8-1' (a range's first end is the smaller)"},
      {{"--seeds", "1,x"}, "--seeds 1,x: " + seeds + "'x'"},
      {{"--seeds", "1-"}, "--seeds 1-: " + seeds + "'1-'"},
      {{"--seeds", "-3"}, "--seeds -3: " + seeds + "'-3'"},
      {{"--seeds", ""}, "--seeds: empty list"},
      {{"--figure", "2", "--seeds", "1-8"}, "--seeds is for --figure 3 (Fig. 5's sampled run)"},
      {{"--seed", "-3"}, "--seed -3: must be in [0, 4294967295]"},
      {{"--transition-length", "-3"}, "--transition-length -3: must be >= 0"},
      {{"--transition-start", "-1"}, "--transition-start -1: must be >= 0"}};
  for (const auto& [flag, message] : cases) {
    std::vector<std::string> args = {"--out", out};
    if (flag[0] != "--figure") args.insert(args.end(), {"--figure", "3"});
    args.insert(args.end(), flag.begin(), flag.end());
    const auto r = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/figures", args);
    INFO(flag[0] << " " << flag[1]);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains(message));
  }
  const auto none = tclvm::test::run_program(std::string(TCLVM_DRIVERS_DIR) + "/figures", {"--out", out});
  CHECK(none.status == 1);
  CHECK_THAT(none.err, Contains("--figure is required (1, 2 or 3)"));
}
