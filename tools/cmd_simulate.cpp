// tclvm simulate --model M.tclvm --from run --to walk --steps 200 --bvh OUT.bvh: motion
// from a trained model's mixture of activity dynamics (section 6.4, Figs. 4-5), the
// mapping's mean pose at every simulated latent point, written as BVH (and the latent
// trajectory as CSV).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "commands.h"
#include "flag_checks.h"
#include "compute/make_backend.h"
#include "data/simulated_motion.h"
#include "infer/model_simulation.h"
#include "mocap/bvh.h"
#include "mocap/bvh_pose.h"
#include "mocap/text.h"
#include "model/latent_variable_model.h"
#include "motion_input.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace po = boost::program_options;

namespace tclvm::cli {

namespace {
Eigen::RowVectorXd parse_point(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw Error("--x0 '" + text + "': expected comma-separated numbers, e.g. 0.5,-1,0.2");
    v.push_back(x);
  }
  return Eigen::Map<Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

int run_simulate(const Args& args) {
  po::options_description opts(
      "tclvm simulate --model M.tclvm --from ACTIVITY [--to ACTIVITY] --bvh OUT.bvh: motion from the model's "
      "mixture of activity dynamics");
  std::string model_path, from, to, bvh, csv, x0_text, device, noise;
  long steps = 200, start = 60, length = 60;
  long long seed = 1;  // checked into an unsigned below: the parser wraps -3 into one
  double fps = 30;
  opts.add_options()("help,h", "this help")
      ("model", po::value(&model_path), "model file (.tclvm) with GPDM dynamics, required")
      ("from", po::value(&from), "activity to start in (one of the model's), required")
      ("to", po::value(&to), "activity to transition to (default: --from, no transition)")
      ("steps", po::value(&steps)->default_value(200), "simulated steps (1 to 1000000)")
      ("transition-start", po::value(&start)->default_value(60), "step at which the weights start moving to --to")
      ("transition-length", po::value(&length)->default_value(60), "steps the linear ramp from --from to --to takes")
      ("sample", "draw each step from the mixture's predictive instead of following its mean")
      ("seed", po::value(&seed)->default_value(1), "random seed for --sample")
      ("noise", po::value(&noise)->default_value("predictive"),
       "what --sample draws: predictive (the mixture's predictive variance), process (the dynamics noise only) or "
       "free (that noise on the free latent dimensions only, the back-constrained ones follow the mean: sampled "
       "motion stays on the learned cycles)")
      ("x0", po::value(&x0_text), "start point, comma-separated latent coordinates (default: the first training "
                                 "frame of --from)")
      ("fps", po::value(&fps)->default_value(30), "frame rate written to the BVH (a model trained on BVH files: theirs unless given)")
      ("device", po::value(&device), (std::string(compute::kDeviceFlagHelp) + "; auto is the CPU backend here (auto times training's objective, not this command's work)").c_str())
      ("bvh", po::value(&bvh), "BVH file to write, required")
      ("csv", po::value(&csv), "also write the latent trajectory: step, x0..x{q-1}, weights, pose variance");
  const auto vm = parse_options_or_help(args, opts);
  if (!vm) return 0;  // --help
  if (model_path.empty()) throw Error("--model is required (a model file written by tclvm train or the figure drivers)");
  if (from.empty()) throw Error("--from is required (the activity to start in)");
  if (bvh.empty()) throw Error("--bvh is required (the BVH file to write)");
  const long most = infer::ModelSimulationOptions::kMaxSteps;  // memory: model_simulation.h
  if (steps < 1 || steps > most)
    throw Error("--steps " + std::to_string(steps) + ": must be >= 1 and at most " + std::to_string(most));
  if (start < 0) throw Error("--transition-start " + std::to_string(start) + ": must be >= 0");
  if (length < 0) throw Error("--transition-length " + std::to_string(length) + ": must be >= 0");
  if (!(fps > 0) || !std::isfinite(fps)) throw Error("--fps " + mocap::text::format_double(fps) + ": must be > 0 and finite");
  if (noise != "predictive" && noise != "process" && noise != "free")
    throw Error("--noise '" + noise + "' (accepted: predictive, process, free)");
  const unsigned sample_seed = seed_from_flag(seed);
  // Flags that only a sampled simulation reads: given without --sample they would do nothing.
  if (!vm->count("sample"))
    for (const char* f : {"seed", "noise"})
      if (!(*vm)[f].defaulted()) throw Error(std::string("--") + f + " applies to --sample (a sampled simulation)");
  if (vm->count("x0") && x0_text.empty()) throw Error("--x0 is empty: give the start point's coordinates, e.g. 0.5,-1,0.2");
  auto backend = compute::make_backend(device);
  auto model = model::LatentVariableModel::load(*backend, model_path);
  infer::ModelSimulationOptions o;
  o.from = from;
  o.to = to.empty() ? from : to;
  o.steps = steps;
  o.transition_start = start;
  o.transition_length = length;
  o.sample = vm->count("sample") > 0;
  o.noise = noise;
  o.seed = sample_seed;
  if (!x0_text.empty()) o.x0 = parse_point(x0_text);
  const infer::ModelSimulation sim = infer::simulate_model(*model, o);
  const std::string& hierarchy = model->normalisation().bvh_hierarchy;
  if (!hierarchy.empty()) {
    // Trained on BVH files: the motion on their hierarchy (the root's steps summed from 0),
    // at their frame rate unless --fps is given.
    mocap::Bvh out = mocap::parse_bvh(hierarchy, model_path + ": record 'data.bvh_hierarchy'");
    out.frames = mocap::bvh_frames_from_pose(out, sim.poses);
    if (!(*vm)["fps"].defaulted()) out.frame_time = 1 / fps;
    fps = 1 / out.frame_time;
    mocap::write_bvh(bvh, out);
  } else {
    if (sim.poses.cols() != mocap::kPose59Dim)
      throw Error(model_path + ": the model's data has " + std::to_string(sim.poses.cols()) +
                  " columns, a BVH needs the 59-dim pose vector or a model trained on BVH files");
    mocap::write_bvh(bvh, data::bvh_from_poses(sim.poses, {}, fps));
  }
  if (!csv.empty()) {
    std::ostringstream f;  // written at once, atomically, as every file tclvm writes
    f << "step";
    for (Eigen::Index d = 0; d < sim.X.cols(); ++d) f << ",x" << d;
    for (const auto& a : sim.activities) f << ",w_" << a;
    f << ",variance\n";
    f.precision(10);
    for (Eigen::Index t = 0; t < sim.X.rows(); ++t) {
      f << t;
      for (Eigen::Index d = 0; d < sim.X.cols(); ++d) f << "," << sim.X(t, d);
      // Row t is reached with step t-1's weights; the start point shows the first step's.
      const Eigen::Index w = std::max<Eigen::Index>(0, std::min<Eigen::Index>(t - 1, sim.weights.rows() - 1));
      for (Eigen::Index a = 0; a < sim.weights.cols(); ++a) f << "," << sim.weights(w, a);
      f << "," << sim.variance[t] << "\n";
    }
    write_file_atomically(csv, f.str(), "--csv trajectory");
  }
  std::printf("simulated %ld steps from %s to %s (transition at %ld over %ld steps%s) from x0 = [", steps, o.from.c_str(),
              o.to.c_str(), start, length, o.sample ? ", sampled" : ", mean");
  for (Eigen::Index d = 0; d < sim.X.cols(); ++d) std::printf("%s%.4g", d ? ", " : "", sim.X(0, d));
  std::printf("]\nwrote %s (%ld frames at %g fps)%s%s\n", bvh.c_str(), static_cast<long>(sim.X.rows()), fps,
              csv.empty() ? "" : " and ", csv.c_str());
  return 0;
}

}  // namespace tclvm::cli
