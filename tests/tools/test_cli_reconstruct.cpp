// tclvm reconstruct through the binary: a small published-configuration model trained
// in-process on the generated gait (gen_08 held out), the generated trials written as
// ASF/AMC, the right leg of gen_08 removed from frame 40 and filled in, a run trial with
// named bones; errors for unknown channels, frames outside the trial, a
// skeleton of another layout and a model without dynamics.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "compute/make_backend.h"
#include "data/generated.h"
#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "mocap/skeleton.h"
#include "model/model_builder.h"
#include "run_tclvm.h"
#include "support/paths.h"
#include "support/trained_file.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;
using namespace tclvm;
using Eigen::Index;

namespace {
std::string train_model(const std::filesystem::path& dir, bool dynamics) {
  const data::MissingDataProtocol p = data::generated_missing_data();
  const data::Sequences train = p.training.concatenate();
  const std::vector<Index> lengths = train.lengths();
  model::ModelSpec spec = model::ModelSpec::published_table1(3, 20);
  if (!dynamics) spec.dynamics = model::Dynamics::None;
  auto cpu = compute::make_backend("cpu");
  auto m = model::build_model(*cpu, spec, p.normalisation.apply(train.Y),
                              model::Normalisation{p.normalisation.bias.transpose(), p.normalisation.scale.transpose()},
                              model::make_sequences(lengths, train.activities));
  return test::train_and_save(*m, 200, dir / (dynamics ? "table1.tclvm" : "static.tclvm"));
}
}  // namespace

TEST_CASE("tclvm reconstruct fills in a removed leg and keeps every present channel", "[cli][reconstruct]") {
  const auto dir = tclvm::test::temp_dir("cli-reconstruct");
  const std::string model = train_model(dir, true);
  REQUIRE(run_tclvm({"generate", "--out", (dir / "gen").string()}).status == 0);
  const std::string asf = (dir / "gen" / "gen.asf").string(), amc = (dir / "gen" / "30fps" / "gen_08.amc").string();
  const std::string out = (dir / "out.amc").string(), bvh = (dir / "out.bvh").string();
  const auto r = run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--missing", "leg", "--from",
                            "40", "--iterations", "100", "--out", out, "--bvh", bvh});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("7 channel(s) removed from frame 40 on"));
  CHECK_THAT(r.out, Contains("dynamics: walk"));
  CHECK_THAT(r.out, Contains("wrote " + out) && Contains("wrote " + bvh));
  const mocap::Skeleton s = mocap::read_asf(asf);
  const mocap::Motion in = mocap::read_amc(amc, s), res = mocap::read_amc(out, s);
  REQUIRE(res.channels.rows() == in.channels.rows());
  REQUIRE(res.channels.cols() == in.channels.cols());
  // The right leg's channels (pose columns 7-13) change from frame 40 on; nothing else does.
  std::vector<int> leg;
  for (int c = 7; c <= 13; ++c) leg.push_back(mocap::pose59_angle_channels()[c]);
  const Index first = 39;
  double changed = 0, err = 0;
  for (Index t = 0; t < in.channels.rows(); ++t)
    for (Index ch = 0; ch < in.channels.cols(); ++ch) {
      const bool removed = t >= first && std::find(leg.begin(), leg.end(), ch) != leg.end();
      const double d = res.channels(t, ch) - in.channels(t, ch);
      if (!removed) {
        CHECK(d == 0.0);
      } else {
        changed += std::abs(d) > 1e-9;
        err += d * d;
      }
    }
  const double n = static_cast<double>(leg.size() * (in.channels.rows() - first));
  INFO("RMS error of the filled-in leg " << std::sqrt(err / n) << " degrees");
  CHECK(changed == n);                 // filled in by the model, not copied from the input
  CHECK(std::sqrt(err / n) < 20.0);    // and near the truth
  CHECK(mocap::read_bvh(bvh).frames.rows() == in.channels.rows());
  // --dynamics-starts: the same task from the starts under the walk's dynamics; the present
  // channels are still copied, the leg still near the truth.
  const std::string from_path = (dir / "path.amc").string();
  const auto dyn = run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--missing", "leg", "--from",
                              "40", "--iterations", "100", "--dynamics-starts", "--out", from_path});
  INFO(dyn.out << dyn.err);
  REQUIRE(dyn.status == 0);
  CHECK_THAT(dyn.out, Contains("starts: the path of inducing points under the walk dynamics"));
  const mocap::Motion along = mocap::read_amc(from_path, s);
  double derr = 0;
  for (Index t = 0; t < in.channels.rows(); ++t)
    for (Index ch = 0; ch < in.channels.cols(); ++ch) {
      const double d = along.channels(t, ch) - in.channels(t, ch);
      if (t >= first && std::find(leg.begin(), leg.end(), ch) != leg.end()) derr += d * d;
      else CHECK(d == 0.0);
    }
  INFO("RMS error of the leg from the dynamics' starts " << std::sqrt(derr / n) << " degrees");
  CHECK(std::sqrt(derr / n) < 20.0);
  // A run trial, bones and single DOFs named: the dynamics are chosen from its complete
  // frames with both activities' evidence printed (which one wins on this 200-iteration
  // model is not asserted: choose_dynamics' own test checks the choice).
  const auto run = run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc",
                              (dir / "gen" / "30fps" / "gen_10.amc").string(), "--missing", "rfemur,rtibia.rx",
                              "--from", "20", "--iterations", "30", "--out", (dir / "run.amc").string()});
  INFO(run.out << run.err);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.out, Contains("4 channel(s) removed") && Contains("-log evidence of its 18 complete frames: walk") &&
                          Contains(" run "));
  // The same trial with the dynamics chosen by validation: the removed channels rehearsed on
  // the last complete frames under each activity's dynamics, their errors printed.
  const auto validated = run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc",
                                    (dir / "gen" / "30fps" / "gen_10.amc").string(), "--missing", "rfemur,rtibia.rx",
                                    "--from", "20", "--iterations", "30", "--dynamics-choice", "validation", "--out",
                                    (dir / "run-validated.amc").string()});
  INFO(validated.out << validated.err);
  REQUIRE(validated.status == 0);
  CHECK_THAT(validated.out, Contains("RMS error of the columns hidden from the last") &&
                                Contains("of its 18 complete frames: walk") && Contains(" run "));

  // A trial recorded without the right shin and foot: their lines are in no frame. No
  // --missing: they are filled in every frame, everything else is copied.
  std::ifstream f(amc);
  std::string text, line;
  while (std::getline(f, line))
    if (line.rfind("rtibia ", 0) != 0 && line.rfind("rfoot ", 0) != 0) text += line + "\n";
  const std::string lacking = (dir / "lacking.amc").string(), filled = (dir / "filled.amc").string();
  std::ofstream(lacking) << text;
  const auto absent = run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", lacking, "--iterations", "100",
                                 "--out", filled});
  INFO(absent.out << absent.err);
  REQUIRE(absent.status == 0);
  CHECK_THAT(absent.out, Contains("absent from the file: rtibia, rfoot (3 pose channel(s), filled in every frame)"));
  const mocap::Motion full = mocap::read_amc(filled, s);
  REQUIRE(full.channels.rows() == in.channels.rows());
  CHECK(full.channels.allFinite());
  std::vector<int> shin_foot;
  for (int c : {10, 11, 12}) shin_foot.push_back(mocap::pose59_angle_channels()[c]);  // rtibia.rx, rfoot.rx, rfoot.rz
  double ferr = 0;
  for (Index t = 0; t < in.channels.rows(); ++t)
    for (Index ch = 0; ch < in.channels.cols(); ++ch) {
      const double d = full.channels(t, ch) - in.channels(t, ch);
      if (std::find(shin_foot.begin(), shin_foot.end(), ch) == shin_foot.end()) CHECK(d == 0.0);
      else ferr += d * d;
    }
  const double fn = static_cast<double>(shin_foot.size() * in.channels.rows());
  INFO("RMS error of the filled-in shin and foot " << std::sqrt(ferr / fn) << " degrees");
  CHECK(std::sqrt(ferr / fn) < 20.0);
}

TEST_CASE("tclvm reconstruct: bad input is a clear error", "[cli][reconstruct][errors]") {
  const auto dir = tclvm::test::temp_dir("cli-reconstruct-bad");
  const std::string model = train_model(dir, true), static_model = train_model(dir, false);
  REQUIRE(run_tclvm({"generate", "--out", (dir / "gen").string()}).status == 0);
  const std::string asf = (dir / "gen" / "gen.asf").string(), amc = (dir / "gen" / "30fps" / "gen_08.amc").string();
  const std::string out = (dir / "out.amc").string();
  const auto run = [&](const std::string& m, const std::string& skel, const std::string& missing, const std::string& from) {
    return run_tclvm({"reconstruct", "--model", m, "--asf", skel, "--amc", amc, "--missing", missing, "--from", from,
                      "--iterations", "5", "--out", out});
  };
  test::check_failed(run(model, asf, "rfemur,rfoo", "40"), Contains("'rfoo' is not a channel") && Contains("rtibia"));
  test::check_failed(run(model, asf, "root.ty", "40"), Contains("'root.ty' is not a channel"));
  // A set in a list: said so (it was "'leg' is not a channel ... (accepted: leg, ...)").
  test::check_failed(run(model, asf, "leg,body", "40"),
                     Contains("'leg' is a whole set of the protocol: give it alone (--missing leg)"));
  // The outputs are checked before the optimisation (a --bvh folder failed after the AMC was written).
  test::check_failed(run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--missing", "leg", "--from",
                                "40", "--iterations", "5", "--out", out, "--bvh", dir.string()}),
                     Contains("--bvh") && Contains(dir.string()));
  CHECK_FALSE(std::filesystem::exists(out));
  test::check_failed(run(model, asf, "leg", "100000"), Contains("--from 100000: outside the trial"));
  test::check_failed(run(model, asf, "leg", "1"), Contains("--from 1: outside the trial") && Contains("at the earliest"));
  // One complete pose row cannot tell walk from run.
  test::check_failed(run(model, asf, "leg", "3"), Contains("1 complete frame"));
  // A valid skeleton of another layout: the left femur renamed.
  std::ifstream f(asf);
  std::stringstream text;
  text << f.rdbuf();
  std::string a = text.str();
  for (auto at = a.find("lfemur"); at != std::string::npos; at = a.find("lfemur", at)) a.replace(at, 6, "lthigh");
  const std::string other = (dir / "other.asf").string();
  std::ofstream(other) << a;
  test::check_failed(run(model, other, "leg", "40"), Contains("does not match the model's 59-dim pose vector"));
  test::check_failed(run(static_model, asf, "leg", "40"), Contains("has no dynamics"));
  test::check_failed(run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--missing", "leg",
                                "--from", "40", "--dynamics-choice", "likelihood", "--out", out}),
                     Contains("--dynamics-choice 'likelihood': accepted evidence, validation"));
  test::check_failed(run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--missing", "leg", "--out", out}),
               Contains("--from is required"));
  test::check_failed(run_tclvm({"reconstruct", "--model", model, "--asf", asf, "--amc", amc, "--out", out}),
               Contains("--missing is required") && Contains("gives every bone"));
}
