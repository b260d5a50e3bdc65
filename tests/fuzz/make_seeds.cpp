// Writes the seed corpora of the fuzzers from the generated gait (never from CMU data):
// DIR/asf/gait.asf, DIR/amc/gait.amc (a few frames), DIR/bvh/gait.bvh, and
// DIR/model/*.tclvm (small FITC, exact and back-constrained models with dynamics).
#include <cstdio>
#include <filesystem>

#include "compute/make_backend.h"
#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "mocap/text.h"
#include "mocap/pose59.h"
#include "model/model_builder.h"
#include "synth/gait.h"

namespace fs = std::filesystem;
using namespace tclvm;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* sub : {"asf", "amc", "bvh", "model"}) fs::create_directories(dir / sub);
  const synth::GeneratedGait g = synth::generate_gait();
  mocap::Motion few = g.trials[0].motion;
  few.channels = few.channels.topRows(3).eval();
  few.frame_numbers.resize(3);
  mocap::text::write_file(dir / "asf" / "gait.asf", mocap::format_asf(g.skeleton), "seed");
  mocap::text::write_file(dir / "amc" / "gait.amc", mocap::format_amc(few, g.skeleton), "seed");
  mocap::text::write_file(dir / "bvh" / "gait.bvh", mocap::format_bvh(mocap::motion_to_bvh(g.skeleton, few)), "seed");
  auto cpu = compute::make_backend("cpu");
  const Eigen::MatrixXd Y = mocap::channels_to_pose59(g.trials[0].motion.channels).topRows(24);
  const Eigen::MatrixXd Yc = Y.rowwise() - Y.colwise().mean();
  const auto model = [&](const char* name, const std::string& approx, bool bc, const std::string& dynamics) {
    model::ModelSpec s;
    s.model.latent_dim = 2;
    s.model.inducing = 5;
    s.model.mapping.approx = model::parse_approximation(approx, "seed model");
    if (bc) s.back_constraint = model::BackConstraintSpec::parse("mlp:3");
    s.dynamics = model::parse_dynamics(dynamics, "seed model");
    s.dynamics_config.inducing = 4;
    build_model(*cpu, s, Yc, {}, model::make_sequences({14, 10}, {"walk", "run"}))->save((dir / "model" / name).string());
  };
  model("fitc.tclvm", "fitc", false, "none");
  model("exact.tclvm", "full", false, "none");
  model("bc_dynamics.tclvm", "fitc", true, "gp-fitc");
  std::printf("fuzz seeds written to %s\n", dir.string().c_str());
  return 0;
}
