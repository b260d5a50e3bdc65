// tclvm train through the binary: the Table 1 model structure (MLP back-constraint, FITC
// GPDM per activity on differences) on the generated gait, its model file, resuming, and
// flag errors that list what is accepted.
#include <catch2/catch.hpp>

#include "run_tclvm.h"
#include "support/paths.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;

TEST_CASE("tclvm train fits a back-constrained GP-LVM with per-activity dynamics", "[cli][train]") {
  const auto dir = tclvm::test::temp_dir("cli-train");
  const std::string model = (dir / "m.tclvm").string();
  const auto r = run_tclvm({"train", "--iterations", "20", "-M", "25", "--dynamics", "gp-fitc", "--dynamics-diff",
                            "--dynamics-inducing", "20", "--back-constraint", "mlp:10", "--activities",
                            "walk:1-8 run:9-12", "--checkpoint-every", "10", "--out", model});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("back-constraint: mlp(H=10)"));
  CHECK_THAT(r.out, Contains("dynamics: GPDM (fitc, differences) per activity: walk run"));
  CHECK_THAT(r.out, Contains("wrote " + model));
  CHECK_THAT(r.out, Contains("then the dynamics' hyperparameters fitted with X held ("));
  const auto info = run_tclvm({"info", model});
  CHECK(info.status == 0);
  CHECK_THAT(info.out, Contains("mapping,x_prior,dynamics"));
  CHECK_THAT(info.out, Contains("one dynamics per activity: walk,run"));
  CHECK_THAT(info.out, Contains("back-constraint 0: mlp (10 hidden units) on latent dimension(s) 0 1 2"));
  // Resuming continues from the saved iteration count.
  const auto more = run_tclvm({"train", "--resume", model, "--iterations", "30", "--checkpoint-every", "10", "--out", model});
  INFO(more.out << more.err);
  CHECK(more.status == 0);
  CHECK_THAT(more.out, Contains("resuming " + model + " at iteration 20"));
  CHECK_THAT(more.out, !Contains("dynamics' hyperparameters fitted"));  // fitted once, at iteration 20
}

TEST_CASE("tclvm train rejects bad model flags naming the accepted values", "[cli][train]") {
  using tclvm::test::check_tclvm_refuses;
  check_tclvm_refuses({"train", "--dynamics", "lds", "--out", "x.tclvm"}, Contains("accepted none, gp, gp-fitc"));
  check_tclvm_refuses({"train", "--back-constraint", "mlp", "--out", "x.tclvm"}, Contains("mlp:HIDDEN_UNITS"));
  check_tclvm_refuses({"train", "--dynamics-diff", "--out", "x.tclvm"}, Contains("need --dynamics gp or gp-fitc"));
  check_tclvm_refuses({"train", "--inducing-placement", "farthest", "--out", "x.tclvm"},
                      Contains("--inducing-placement 'farthest': accepted spaced, per-activity"));
  check_tclvm_refuses({"train", "--dynamics", "gp", "--activities", "walk:40", "--out", "x.tclvm"},
                      Contains("names none of the data's trials"));
}

TEST_CASE("tclvm train --learn-scales learns one scale per column, shown by info, kept on resume", "[cli][train][scales]") {
  const auto dir = tclvm::test::temp_dir("cli-scales");
  const std::string model = (dir / "s.tclvm").string(), plain = (dir / "p.tclvm").string();
  const auto r = run_tclvm({"train", "--learn-scales", "--iterations", "25", "-M", "20", "--device", "cpu", "--out", model});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto info = run_tclvm({"info", model});
  CHECK(info.status == 0);
  // The generated gait's columns are not explained equally well: the scales spread.
  CHECK_THAT(info.out, Contains("learned output scales (geometric mean 1): min 0."));
  const auto more = run_tclvm({"train", "--resume", model, "--iterations", "30", "--device", "cpu", "--out", model});
  CHECK(more.status == 0);
  CHECK_THAT(run_tclvm({"info", model}).out, Contains("learned output scales"));
  // A model without them is not given them by a resume.
  REQUIRE(run_tclvm({"train", "--iterations", "5", "-M", "20", "--device", "cpu", "--out", plain}).status == 0);
  CHECK_THAT(run_tclvm({"info", plain}).out, !Contains("learned output scales"));
  const auto e = run_tclvm({"train", "--resume", plain, "--learn-scales", "--iterations", "9", "--device", "cpu", "--out", plain});
  CHECK(e.status == 1);
  CHECK_THAT(e.err, Contains("--learn-scales contradicts the model being resumed"));
}

TEST_CASE("tclvm train --inducing-placement per-activity: shown by info, kept on resume", "[cli][train]") {
  const auto dir = tclvm::test::temp_dir("cli-placement");
  const std::string model = (dir / "a.tclvm").string(), plain = (dir / "p.tclvm").string();
  const auto r = run_tclvm({"train", "--inducing-placement", "per-activity", "--dynamics", "gp-fitc", "--iterations",
                            "5", "-M", "20", "--dynamics-inducing", "20", "--device", "cpu", "--out", model});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(run_tclvm({"info", model}).out, Contains("M = 20 tied inducing points (per-activity frames)"));
  REQUIRE(run_tclvm({"train", "--dynamics", "gp-fitc", "--iterations", "5", "-M", "20", "--dynamics-inducing", "20",
                     "--device", "cpu", "--out", plain}).status == 0);
  CHECK_THAT(run_tclvm({"info", plain}).out, Contains("M = 20 tied inducing points") && !Contains("per-activity"));
  const auto same = run_tclvm({"train", "--resume", model, "--inducing-placement", "per-activity", "--iterations", "8",
                               "--device", "cpu", "--out", model});
  CHECK(same.status == 0);
  const auto e = run_tclvm({"train", "--resume", model, "--inducing-placement", "spaced", "--iterations", "9",
                            "--device", "cpu", "--out", model});
  CHECK(e.status == 1);
  CHECK_THAT(e.err, Contains("--inducing-placement spaced contradicts the model being resumed") &&
                        Contains("has per-activity"));
  // The full GP has no inducing points to place: refused, not ignored.
  const auto full = run_tclvm({"train", "--inducing-placement", "per-activity", "--approx", "full", "--iterations", "2",
                               "--device", "cpu", "--out", (dir / "f.tclvm").string()});
  CHECK(full.status == 1);
  CHECK_THAT(full.err, Contains("inducing placement per-activity places FITC's inducing points") &&
                           Contains("approx full"));
}

TEST_CASE("tclvm train --pose-frame heading: the frame shown by info, kept on resume, simulated back, refused by "
          "reconstruct", "[cli][train][heading]") {
  const auto dir = tclvm::test::temp_dir("cli-heading");
  const std::string model = (dir / "h.tclvm").string();
  const auto r = run_tclvm({"train", "--pose-frame", "heading", "--dynamics", "gp", "--iterations", "5", "-M", "20",
                            "--device", "cpu", "--out", model});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("12 trials (poses in the heading frame)"));
  CHECK_THAT(run_tclvm({"info", model}).out, Contains("poses in the heading frame"));
  const auto sim = run_tclvm({"simulate", "--model", model, "--from", "run", "--to", "walk", "--steps", "40", "--bvh",
                              (dir / "h.bvh").string()});
  INFO(sim.out << sim.err);
  CHECK(sim.status == 0);
  // The frame is the model's: a resume keeps it and refuses another.
  CHECK(run_tclvm({"train", "--resume", model, "--pose-frame", "heading", "--iterations", "7", "--device", "cpu", "--out",
                   model}).status == 0);
  const auto e = run_tclvm({"train", "--resume", model, "--pose-frame", "world", "--iterations", "9", "--device", "cpu",
                            "--out", model});
  CHECK(e.status == 1);
  CHECK_THAT(e.err, Contains("--pose-frame world contradicts the model being resumed") && Contains("has heading"));
  // reconstruct compares a trial's own vectors with the model's rows: refused, naming the file.
  REQUIRE(run_tclvm({"generate", "--out", (dir / "gen").string()}).status == 0);
  const auto rec = run_tclvm({"reconstruct", "--model", model, "--asf", (dir / "gen" / "gen.asf").string(), "--amc",
                              (dir / "gen" / "30fps" / "gen_08.amc").string(), "--missing", "leg", "--from", "40",
                              "--out", (dir / "out.amc").string()});
  CHECK(rec.status == 1);
  CHECK_THAT(rec.err, Contains(model + ": the model's poses are in the heading frame"));
  tclvm::test::check_tclvm_refuses({"train", "--pose-frame", "up", "--out", (dir / "x.tclvm").string()},
                                   Contains("--pose-frame: pose frame 'up' (accepted: world, heading)"));
}
