// tclvm simulate through the binary: a tiny hybrid model (LLE + periodic back-constraints,
// one GPDM per activity) trained in-process on generated gait, simulated from run to walk
// into a BVH and a latent CSV; errors for a model without dynamics, an unknown activity
// and bad flags.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "compute/make_backend.h"
#include "data/gait_cycles.h"
#include "data/generated.h"
#include "data/normalisation.h"
#include "mocap/bvh.h"
#include "model/model_builder.h"
#include "run_tclvm.h"
#include "support/paths.h"
#include "support/trained_file.h"
#include "synth/gait.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;
using namespace tclvm;
using Eigen::Index;

namespace {
// Writes a hybrid model (dynamics on or off) trained for a few iterations; returns its path.
std::string tiny_model(const std::filesystem::path& dir, bool dynamics) {
  synth::GaitOptions g;
  g.walk_trials = 1;
  g.run_trials = 1;
  const auto set = data::gait_cycles(data::dataset_from_gait(synth::generate_gait(g)), 1);
  const auto norm = data::Normalisation::fit(set.Y);
  model::GaitKnowledge k;
  k.phase = set.phase;
  k.transitions = {std::vector<Index>(set.right_contacts.begin(), set.right_contacts.end()),
                   std::vector<Index>(set.left_contacts.begin(), set.left_contacts.end())};
  model::ModelSpec spec = model::ModelSpec::paper_figure("hybrid");
  if (!dynamics) spec.dynamics = model::Dynamics::None;
  auto cpu = compute::make_backend("cpu");
  auto m = model::build_model(*cpu, spec, norm.apply(set.Y), model::Normalisation{norm.bias.transpose(), norm.scale.transpose()},
                              model::make_sequences(std::vector<Index>(set.lengths.begin(), set.lengths.end()), set.activities),
                              k);
  return test::train_and_save(*m, 20, dir / (dynamics ? "hybrid.tclvm" : "static.tclvm"));
}
}  // namespace

TEST_CASE("tclvm simulate writes a BVH and latent CSV of a run turning into a walk", "[cli][simulate]") {
  const auto dir = tclvm::test::temp_dir("cli-simulate");
  const std::string model = tiny_model(dir, true);
  const std::string bvh = (dir / "sim.bvh").string(), csv = (dir / "sim.csv").string();
  // tclvm info names both similarities of the summed periodic + transition mappings.
  const auto info = run_tclvm({"info", model});
  CHECK_THAT(info.out, Contains("back-constraint 0: kernel (periodic + transition) on latent dimension(s) 1"));
  CHECK_THAT(info.out, Contains("objective terms: mapping,x_prior,lle,dynamics"));
  const auto r = run_tclvm({"simulate", "--model", model, "--from", "run", "--to", "walk", "--steps", "50",
                            "--transition-start", "10", "--transition-length", "20", "--bvh", bvh, "--csv", csv});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("simulated 50 steps from run to walk"));
  CHECK_THAT(r.out, Contains("wrote " + bvh + " (51 frames at 30 fps)"));
  const mocap::Bvh b = mocap::read_bvh(bvh);
  CHECK(b.frames.rows() == 51);
  CHECK(b.frames.allFinite());
  CHECK(std::abs(b.frame_time - 1.0 / 30) < 1e-12);
  std::ifstream f(csv);
  std::string header, line;
  std::getline(f, header);
  CHECK(header == "step,x0,x1,x2,w_walk,w_run,variance");
  int rows = 0;
  std::string last;
  while (std::getline(f, line)) ++rows, last = line;
  CHECK(rows == 51);
  CHECK_THAT(last, Contains(",1,0,"));  // all weight on walk at the end
  // Sampling with a seed is reproducible.
  const std::string s1 = (dir / "s1.csv").string(), s2 = (dir / "s2.csv").string();
  for (const auto& out : {s1, s2})
    REQUIRE(run_tclvm({"simulate", "--model", model, "--from", "run", "--steps", "20", "--sample", "--seed", "3",
                       "--bvh", (dir / "s.bvh").string(), "--csv", out}).status == 0);
  std::stringstream a, c;
  a << std::ifstream(s1).rdbuf();
  c << std::ifstream(s2).rdbuf();
  CHECK(a.str() == c.str());
}

TEST_CASE("tclvm simulate rejects models without dynamics, unknown activities and bad flags", "[cli][simulate]") {
  const auto dir = tclvm::test::temp_dir("cli-simulate-bad");
  const std::string model = tiny_model(dir, true), still = tiny_model(dir, false);
  const std::string bvh = (dir / "x.bvh").string();
  auto r = run_tclvm({"simulate", "--model", model, "--from", "jog", "--bvh", bvh});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("--from activity 'jog' is not in the model (its activities: walk, run)"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--to", "hop", "--bvh", bvh});
  CHECK_THAT(r.err, Contains("--to activity 'hop'"));
  r = run_tclvm({"simulate", "--model", still, "--from", "run", "--bvh", bvh});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("the model has no dynamics"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--steps", "0"});
  CHECK_THAT(r.err, Contains("--steps 0: must be >= 1"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--device", "gpu"});
  CHECK_THAT(r.err, Contains("device 'gpu'") && Contains("cpu, opencl, opencl:PLATFORM:DEVICE"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--x0", "1,2"});
  CHECK_THAT(r.err, Contains("start point has 2 coordinates, the latent space 3"));
  r = run_tclvm({"simulate", "--model", model, "--bvh", bvh});
  CHECK_THAT(r.err, Contains("--from is required"));
  // Found by fuzzing: a negative seed wrapped into an unsigned one; the sampling flags were
  // ignored without --sample; an empty --x0 meant the default start.
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--sample", "--seed", "-3"});
  CHECK_THAT(r.err, Contains("--seed -3: must be in [0, 4294967295]"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--noise", "free"});
  CHECK_THAT(r.err, Contains("--noise applies to --sample"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--seed", "4"});
  CHECK_THAT(r.err, Contains("--seed applies to --sample"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--x0", ""});
  CHECK_THAT(r.err, Contains("--x0 is empty"));
  r = run_tclvm({"simulate", "--model", model, "--from", "run", "--bvh", bvh, "--frobnicate"});
  CHECK(r.status != 0);
  CHECK_THAT(r.err, Contains("frobnicate"));
  const auto h = run_tclvm({"simulate", "--help"});
  CHECK(h.status == 0);
  CHECK_THAT(h.out, Contains("--transition-length"));
}
