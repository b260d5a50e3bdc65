// tclvm train --data *.bvh: BVH files of one hierarchy train (trials bvh_NN in the order
// given, labelled by --activities), info says what the rows are, simulate writes motion on
// the files' hierarchy; mixed, mismatched and heading-frame inputs are refused by name, and
// the commands that need the CMU pose vector refuse such a model.
#include <catch2/catch.hpp>

#include "mocap/bvh.h"
#include "run_tclvm.h"
#include "support/paths.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;

TEST_CASE("tclvm train on BVH files, simulated back onto their hierarchy", "[cli][train][bvh]") {
  const auto dir = tclvm::test::temp_dir("cli-bvh-train");
  REQUIRE(run_tclvm({"generate", "--out", (dir / "g").string(), "--walks", "2", "--runs", "1"}).status == 0);
  std::vector<std::string> files;
  for (int i = 1; i <= 3; ++i) {
    files.push_back((dir / ("t" + std::to_string(i) + ".bvh")).string());
    REQUIRE(run_tclvm({"export", "--amc", (dir / "g" / "30fps" / ("gen_0" + std::to_string(i) + ".amc")).string(),
                       "--bvh", files.back()}).status == 0);
  }
  const std::string model = (dir / "m.tclvm").string();
  const auto r = run_tclvm({"train", "--data", files[0], files[1], files[2], "--activities", "walk:1-2 run:3",
                            "--dynamics", "gp", "-M", "20", "--iterations", "30", "--device", "cpu", "--out", model});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("data: 3 BVH file(s) (trials bvh_01.. in the order given)") && Contains("x 96 dims, 3 trials"));
  CHECK_THAT(r.out, Contains("per activity: walk run"));
  const auto info = run_tclvm({"info", model});
  CHECK_THAT(info.out, Contains("poses: the channels of a BVH hierarchy of 38 nodes (ROOT root), 96 channels"));
  const std::string sim = (dir / "sim.bvh").string();
  const auto s = run_tclvm({"simulate", "--model", model, "--from", "walk", "--steps", "50", "--bvh", sim});
  INFO(s.out << s.err);
  REQUIRE(s.status == 0);
  CHECK_THAT(s.out, Contains("(51 frames at 30 fps)"));
  const tclvm::mocap::Bvh out = tclvm::mocap::read_bvh(sim), in = tclvm::mocap::read_bvh(files[0]);
  CHECK(out.channel_count() == in.channel_count());
  CHECK(out.joints.size() == in.joints.size());
  CHECK(out.frames.rows() == 51);
  CHECK(out.frames.allFinite());
  // It walks on: the root goes forward (x or z moves by more than a body height's tenth).
  const double travel = (out.frames.row(50) - out.frames.row(0)).head(3).norm();
  CHECK(travel > 1.0);
  // The CMU-vector commands refuse it by name.
  const auto rec = run_tclvm({"reconstruct", "--model", model, "--asf", (dir / "g" / "gen.asf").string(), "--amc",
                              (dir / "g" / "30fps" / "gen_01.amc").string(),
                              "--missing", "leg", "--from", "20", "--out", (dir / "r.amc").string()});
  CHECK(rec.status == 1);
  CHECK_THAT(rec.err, Contains("the model was trained on 96"));
  const auto ex = run_tclvm({"explore", "--model", model, "--out", (dir / "e.html").string()});
  CHECK(ex.status == 1);
  CHECK_THAT(ex.err, Contains("the explorer draws the 59-dim pose vector"));

  // Refused: AMC and BVH together, another hierarchy, --asf, the heading frame.
  const std::string amc = (dir / "g" / "30fps" / "gen_01.amc").string(), out_model = (dir / "x.tclvm").string();
  tclvm::test::check_tclvm_refuses({"train", "--data", files[0], amc, "--out", out_model},
                                   Contains("give AMC files or BVH files, not both"));
  tclvm::test::check_tclvm_refuses({"train", "--data", files[0], (dir / "g" / "trials.csv").string(), "--out", out_model},
                                   Contains("trials.csv: expected .bvh files, as the others (got '.csv')"));
  const std::string other = (tclvm::test::fixtures_dir() / "small" / "two_joint.bvh").string();
  tclvm::test::check_tclvm_refuses({"train", "--data", files[0], other, "--out", out_model},
                                   Contains("its joints and channels are not those of") && Contains("7 against 96"));
  tclvm::test::check_tclvm_refuses({"train", "--data", files[0], files[1], "--asf", "x.asf", "--out", out_model},
                                   Contains("--asf is for AMC files"));
  tclvm::test::check_tclvm_refuses({"train", "--data", files[0], files[1], "--pose-frame", "heading", "--out", out_model},
                                   Contains("BVH poses stay in the world frame"));
}
