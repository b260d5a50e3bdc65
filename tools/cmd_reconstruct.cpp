// tclvm reconstruct --model M --asf S --amc TRIAL.amc --missing leg|body|CHANNELS --from FRAME
//                   --out OUT.amc [--bvh OUT.bvh]: a user's own trial with some joints removed
// from a frame on, filled in by a trained model with the authors' procedure (section 7,
// lib/infer/reconstruct.h) and written back as motion. Present channels are copied
// unchanged; only the removed channels of the removed frames are replaced. Bones the AMC
// does not give at all (a trial recorded without them) are missing in every frame and
// filled in too; then --missing and --from may be left out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>

#include "commands.h"
#include "flag_checks.h"
#include "compute/make_backend.h"
#include "data/missing_data_protocol.h"
#include "infer/model_reconstruction.h"
#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "model/latent_variable_model.h"
#include "priors/gpdm_prior.h"
#include "motion_input.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace po = boost::program_options;

namespace tclvm::cli {

namespace {
// The 0-based pose-vector columns --missing names: a protocol set (leg, body), or a
// comma-separated list of bone DOFs ("rfemur.rx") and whole bones ("rtibia"). Root
// columns are not accepted: the pose vector holds the root as frame-to-frame deltas.
std::vector<int> missing_columns(const std::string& text) {
  for (const auto& set : data::protocol_missing_sets())
    if (set.name == text) return set.columns;
  const auto names = mocap::pose59_column_names();
  std::set<int> cols;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');) {
    for (const auto& set : data::protocol_missing_sets())
      if (set.name == item)
        throw Error("--missing '" + text + "': '" + item + "' is a whole set of the protocol: give it alone (--missing " +
                    item + "), or list bones and DOFs");
    bool found = false;
    for (int c = 0; c < mocap::kPose59Angles; ++c)
      if (names[c] == item || names[c].rfind(item + ".", 0) == 0) cols.insert(c), found = true;
    if (!found) {
      std::string bones;
      for (int c = 0; c < mocap::kPose59Angles; ++c) {
        const std::string bone = names[c].substr(0, names[c].find('.'));
        if (bones.find(" " + bone + " ") == std::string::npos && bones.rfind(bone + " ", 0) != 0) bones += bone + " ";
      }
      throw Error("--missing '" + text + "': '" + item + "' is not a channel the model reconstructs (accepted: leg, "
                  "body, or comma-separated bones or bone DOFs such as rfemur or rfemur.rx; bones: " + bones + ")");
    }
  }
  if (cols.empty()) throw Error("--missing is empty (accepted: leg, body, or bones / DOFs such as rfemur.rx)");
  return {cols.begin(), cols.end()};
}
}  // namespace

int run_reconstruct(const Args& args) {
  po::options_description opts(
      "tclvm reconstruct --model M.tclvm --asf S.asf --amc TRIAL.amc --missing leg|body|CHANNELS --from FRAME "
      "--out OUT.amc [--bvh OUT.bvh]: fill in removed joints of a trial with a trained model (the authors' procedure)");
  std::string model_path, asf, amc, missing, out, bvh, device, dynamics_choice;
  long from = 0, iterations = 1000;
  bool dynamics_starts = false;
  opts.add_options()("help,h", "this help")
      ("model", po::value(&model_path), "model file (.tclvm) trained on the 59-dim pose vector with GPDM dynamics, required")
      ("asf", po::value(&asf), "skeleton of the trial (CMU subject-35 layout), required")
      ("amc", po::value(&amc), "the trial, required")
      ("missing", po::value(&missing), "what is removed: leg (the right leg), body (the upper body), or comma-separated "
                                       "bones / bone DOFs (rfemur,rtibia.rx); required unless the AMC lacks bones, "
                                       "which are filled in every frame")
      ("from", po::value(&from), "first AMC frame (as numbered in the file) whose --missing channels are removed; the "
                                 "frames before it keep them; required with --missing")
      ("iterations", po::value(&iterations)->default_value(1000), "L-BFGS evaluations of the joint optimisation")
      ("dynamics-starts", po::bool_switch(&dynamics_starts),
       "start the frames on the path of inducing points chosen for the whole trial under the dynamics, not each "
       "frame at its own best (beyond the paper: no start jumps across the latent space)")
      ("dynamics-choice", po::value(&dynamics_choice)->default_value("evidence"),
       "how the dynamics are chosen among the model's activities: evidence (the Laplace evidence of the complete "
       "frames) | validation (the --missing channels rehearsed on the last complete frames, the dynamics that "
       "reconstruct them best; beyond the paper)")
      ("device", po::value(&device), (std::string(compute::kDeviceFlagHelp) + "; auto is the CPU backend here (auto times training's objective, not this command's work)").c_str())
      ("out", po::value(&out), "AMC file to write, required")
      ("bvh", po::value(&bvh), "also write the result as BVH");
  const auto vm = parse_options_or_help(args, opts);
  if (!vm) return 0;  // --help
  for (const auto& [flag, value] : std::vector<std::pair<std::string, std::string>>{
           {"model", model_path}, {"asf", asf}, {"amc", amc}, {"out", out}})
    if (value.empty()) throw Error("--" + flag + " is required");
  if (!missing.empty() && !vm->count("from"))
    throw Error("--from is required with --missing (the first frame whose --missing channels are removed)");
  if (missing.empty() && vm->count("from")) throw Error("--from needs --missing (the channels removed from it on)");
  check_flag_range("iterations", iterations, 1, std::numeric_limits<int>::max(), "NLopt counts evaluations in an int");
  const infer::DynamicsCriterion criterion = infer::parse_dynamics_criterion(dynamics_choice, "--dynamics-choice");
  const std::vector<int> removed = missing.empty() ? std::vector<int>{} : missing_columns(missing);
  // Before the optimisation, not after it: a --bvh that is a folder failed once the AMC was written.
  check_writable_output(out, "--out");
  if (!bvh.empty()) check_writable_output(bvh, "--bvh");

  const mocap::Skeleton skeleton = mocap::read_asf(asf);
  try {
    mocap::check_pose59_layout(skeleton);
  } catch (const Error& e) {
    throw Error("--asf " + asf + ": the skeleton does not match the model's 59-dim pose vector (CMU subject-35 "
                "layout): " + e.what());
  }
  mocap::AmcOptions amc_options;
  amc_options.allow_absent_bones = true;
  const mocap::Motion motion = mocap::read_amc(amc, skeleton, amc_options);
  const long T = motion.frame_count();
  if (T < 3) throw Error(amc + ": " + std::to_string(T) + " frame(s); the pose vector and its dynamics need at least 3");
  // The pose columns of bones absent from the file: missing in every frame. Channels the
  // pose vector leaves out (clavicles, fingers) cannot be reconstructed; they are written as 0.
  std::vector<int> absent, unmodelled;
  for (int c = 0; c < mocap::kPose59Angles; ++c)
    if (std::isnan(motion.channels(0, mocap::pose59_angle_channels()[c]))) absent.push_back(c);
  for (int ch : mocap::pose59_dropped_channels())
    if (std::isnan(motion.channels(0, ch))) unmodelled.push_back(ch);
  if (removed.empty() && absent.empty())
    throw Error("--missing is required: " + amc + " gives every bone, so there is nothing to fill in (accepted: leg, "
                "body, or bones / DOFs such as rfemur.rx)");
  if (missing.empty()) from = motion.frame_numbers[1];  // nothing removed from a frame on
  const auto it = std::find(motion.frame_numbers.begin(), motion.frame_numbers.end(), from);
  if (it == motion.frame_numbers.end() || it == motion.frame_numbers.begin())
    throw Error("--from " + std::to_string(from) + ": outside the trial " + amc + " (frames " +
                std::to_string(motion.frame_numbers.front()) + ".." + std::to_string(motion.frame_numbers.back()) +
                "; the first frame has no predecessor in the pose vector, so removal starts at frame " +
                (T > 1 ? std::to_string(motion.frame_numbers[1]) : std::string("2")) + " at the earliest)");
  const long first = it - motion.frame_numbers.begin();  // 0-based frame index; pose row first - 1

  auto backend = compute::make_backend(device);
  auto model = model::LatentVariableModel::load(*backend, model_path);
  if (model->Y().cols() != mocap::kPose59Dim)
    throw Error(model_path + ": the model was trained on " + std::to_string(model->Y().cols()) +
                "-dim data, not the 59-dim pose vector of an ASF/AMC trial");
  model::require_world_pose_frame(*model, model_path, "reconstruct");
  if (!model->find_term<model::GpdmPrior>())
    throw Error(model_path + ": the model has no dynamics; the authors' procedure needs them (train with --dynamics)");

  // The trial as pose rows in original units; the removed and absent entries are missing.
  // The frames before the gap, with every column the trial has, choose the dynamics.
  const Eigen::MatrixXd pose = mocap::channels_to_pose59(motion.channels);
  const Eigen::Index R = pose.rows(), D = pose.cols(), gap = first - 1;
  infer::Observed obs = infer::Observed::missing_columns(R, D, {removed.begin(), removed.end()}, missing.empty() ? R : gap);
  for (int c : absent) obs.mask.col(c).setConstant(false);
  infer::ModelReconstructionOptions ro;
  ro.procedure = infer::Procedure::Authors;
  ro.iterations = iterations;
  ro.dynamics_starts = dynamics_starts;
  ro.dynamics_choice = criterion;
  const infer::ModelReconstruction rec = infer::reconstruct_with_model(*model, pose, obs, ro);
  std::printf("%s: %ld frames", amc.c_str(), T);
  if (!missing.empty()) std::printf("; %zu channel(s) removed from frame %ld on (%ld frames)", removed.size(), from, T - first);
  std::printf("\n");
  if (!motion.absent_bones.empty()) {
    std::string bones;
    for (const auto& b : motion.absent_bones) bones += (bones.empty() ? "" : ", ") + b;
    std::printf("absent from the file: %s (%zu pose channel(s), filled in every frame", bones.c_str(), absent.size());
    if (!unmodelled.empty()) std::printf("; %zu channel(s) the model does not know are written as 0", unmodelled.size());
    std::printf(")\n");
  }
  std::printf("dynamics: %s", rec.activity.c_str());
  if (rec.choice) {
    std::printf(" (%s)", infer::describe(*rec.choice, rec.activities).c_str());
  } else {
    std::printf(" (the model's only dynamics)");
  }
  std::printf("\n");
  if (dynamics_starts) std::printf("starts: the path of inducing points under the %s dynamics\n", rec.activity.c_str());
  std::printf("authors' objective %.6g -> %.6g\n", rec.result.initial_objective, rec.result.objective);

  // Back to channels; only the removed channels of the removed frames change.
  const Eigen::MatrixXd channels =
      mocap::pose59_to_channels(rec.result.Y, mocap::pose59_start(motion.channels), Eigen::RowVectorXd(motion.channels.row(0)));
  mocap::Motion result = motion;
  for (int c : removed) {
    const int ch = mocap::pose59_angle_channels()[c];
    for (long t = first; t < T; ++t) result.channels(t, ch) = channels(t - 1, ch);
  }
  // Absent channels in every frame; the first frame has no pose row (the pose vector
  // starts at frame 2), so it takes the second frame's value.
  for (int c : absent) {
    const int ch = mocap::pose59_angle_channels()[c];
    for (long t = 1; t < T; ++t) result.channels(t, ch) = channels(t - 1, ch);
    result.channels(0, ch) = channels(0, ch);
  }
  for (int ch : unmodelled) result.channels.col(ch).setZero();
  mocap::write_amc(out, result, skeleton);
  std::printf("wrote %s\n", out.c_str());
  if (!bvh.empty()) {
    mocap::write_bvh(bvh, mocap::motion_to_bvh(skeleton, result));
    std::printf("wrote %s\n", bvh.c_str());
  }
  return 0;
}

}  // namespace tclvm::cli
