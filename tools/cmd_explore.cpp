// tclvm explore --model M.tclvm --out DIR: a self-contained HTML page (DIR/explorer.html)
// for moving through a trained model's latent space. The page holds the training latent
// points (coloured by activity and sequence), the mapping's posterior in closed form
// (inputs U, weights W, Q: mean(x) = k(x, U) W, var(x) = k(x, x) - k(x, U) Q k(U, x);
// U = Z for FITC, X for the exact GP), the kernel's hyperparameters, the normalisation and
// the skeleton, so that its JavaScript predicts the pose under the mouse, undoes the 59-dim
// representation and runs forward kinematics itself. Trajectory CSVs (tclvm simulate
// --csv, or any CSV with columns x0..x{q-1}), the latent paths of CMU-35 motions found by
// reconstruction, and true motions can be overlaid and played side by side.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "animation_input.h"
#include "commands.h"
#include "compute/make_backend.h"
#include "data/normalisation.h"
#include "infer/model_posterior.h"
#include "infer/predictive.h"
#include "infer/reconstruct.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "priors/gpdm_prior.h"
#include "model/latent_variable_model.h"
#include "motion_input.h"
#include "page_kernel.h"
#include "synth/gait.h"
#include "util/error.h"
#include "util/safe_file.h"
#include "web_page.h"

namespace po = boost::program_options;

namespace tclvm::cli {

namespace {

// The training sequences and their activities: the dynamics term's, or one unlabelled block.
std::string sequences_json(const model::LatentVariableModel& m) {
  std::vector<model::Sequence> seqs;
  if (const auto* d = m.find_term<const model::GpdmPrior>()) seqs = d->sequences();
  if (seqs.empty()) seqs.push_back({0, m.X().rows(), "unlabelled"});
  std::string out = "[";
  for (std::size_t i = 0; i < seqs.size(); ++i)
    out += (i ? "," : "") + JsonObject()
                                .add("activity", json_string(seqs[i].activity))
                                .add("start", std::to_string(seqs[i].start))
                                .add("length", std::to_string(seqs[i].length))
                                .str();
  return out + "]";
}

// A latent trajectory from a CSV whose header names columns x0..x{q-1} (tclvm simulate
// --csv writes step,x0,..,weights,variance). tclvm::Error naming file and line.
Eigen::MatrixXd read_trajectory(const std::string& file, Eigen::Index q) {
  std::ifstream in(file);
  if (!in) throw Error("--trajectory " + file + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw Error(file + ":1: expected a header line with columns x0..x" + std::to_string(q - 1));
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header.push_back(cell);
  }
  std::vector<std::size_t> col(q);
  for (Eigen::Index d = 0; d < q; ++d) {
    const std::string want = "x" + std::to_string(d);
    const auto it = std::find(header.begin(), header.end(), want);
    if (it == header.end())
      throw Error(file + ":1: no column '" + want + "' (the model's latent space has " + std::to_string(q) +
                  " dimensions x0..x" + std::to_string(q - 1) + ")");
    col[d] = static_cast<std::size_t>(it - header.begin());
  }
  std::vector<Eigen::RowVectorXd> rows;
  for (long n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != header.size())
      throw Error(file + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " values, the header has " +
                  std::to_string(header.size()));
    Eigen::RowVectorXd x(q);
    for (Eigen::Index d = 0; d < q; ++d) {
      const std::string& c = cells[col[d]];
      char* end = nullptr;
      x[d] = std::strtod(c.c_str(), &end);
      if (c.empty() || *end != '\0' || !std::isfinite(x[d]))
        throw Error(file + ":" + std::to_string(n) + ": x" + std::to_string(d) + " '" + c + "' is not a finite number");
    }
    rows.push_back(x);
  }
  if (rows.empty()) throw Error(file + ": no trajectory rows after the header");
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), q);
  for (std::size_t r = 0; r < rows.size(); ++r) X.row(static_cast<Eigen::Index>(r)) = rows[r];
  return X;
}

// The latent path of a CMU-35 motion under the model: each frame's latent point found by the
// authors' per-frame procedure (lib/infer/reconstruct) with every column present, from the
// model's posterior (the one the page carries), the columns weighed as the model weighs them
// (infer::observation_model). Its first frame is dropped, as the 59-dim vector does.
struct MotionPath {
  Eigen::MatrixXd X;          // (T - 1) x q
  mocap::Pose59Start start;   // the root of the dropped first frame, where the page starts the path
  double fps = 30;            // the motion's, so the path plays in step with it
};

MotionPath reconstruct_motion(model::LatentVariableModel& m, const std::string& file, const std::string& asf_flag) {
  if (extension_of(file) != ".amc")
    throw Error("--reconstruct " + file + ": expected an .amc motion with the CMU subject-35 layout");
  const mocap::Skeleton s = mocap::read_asf(skeleton_for_amc(file, asf_flag));
  mocap::check_pose59_layout(s);
  const mocap::Motion motion = mocap::read_amc(file, s);
  const data::Normalisation norm{m.normalisation().bias.transpose(), m.normalisation().scale.transpose(), {}};
  const Eigen::MatrixXd Y = norm.apply(mocap::channels_to_pose59(motion.channels));
  infer::Observed all;
  all.mask.setConstant(Y.rows(), Y.cols(), true);
  const infer::ModelPosterior post = infer::model_posterior(m);
  const infer::ObservationModel om = infer::observation_model(post);
  std::printf("reconstructing the latent path of %s (%ld frames)...\n", file.c_str(), static_cast<long>(Y.rows()));
  std::fflush(stdout);
  return {infer::reconstruct_points(om.mapping, om.to_model(Y), all, post.candidates, post.options).X,
          mocap::pose59_start(motion.channels),
          amc_frame_rate(file, 0).first};
}

}  // namespace

int run_explore(const Args& args) {
  po::options_description opts("tclvm explore --model M.tclvm --out DIR: the latent space in a browser page");
  std::string model_path, out, asf, motion_asf;
  std::vector<std::string> trajectories, motions, reconstructions;
  opts.add_options()("help,h", "this help")
      ("model", po::value(&model_path), "model file (.tclvm) trained on 59-dim poses, required")
      ("out", po::value(&out), "folder to write explorer.html into (created when missing), required")
      ("asf", po::value(&asf), "skeleton of the training subject (default: the CMU subject-35 topology with "
                               "generic proportions)")
      ("trajectory", po::value(&trajectories), "latent trajectory CSV to overlay and play (tclvm simulate --csv, "
                                               "or columns x0..x{q-1}); repeatable")
      ("motion", po::value(&motions), "true motion (.bvh, .amc) played beside the trajectories; repeatable")
      ("reconstruct", po::value(&reconstructions), "CMU-35 motion (.amc) whose latent path (each frame's latent point, "
                                                   "lib/infer/reconstruct) is overlaid and played beside it; repeatable")
      ("motion-asf", po::value(&motion_asf), "skeleton of the --motion and --reconstruct AMC files (default: the "
                                             "ASF each names)");
  const auto vm = parse_options_or_help(args, opts);
  if (!vm) return 0;  // --help
  if (model_path.empty()) throw Error("--model is required (a model file written by tclvm train)");
  if (out.empty()) throw Error("--out is required (the folder to write explorer.html into)");
  auto backend = compute::make_backend("cpu");
  auto m = model::LatentVariableModel::load(*backend, model_path);
  const Eigen::Index q = m->X().cols();
  if (q < 2) throw Error(model_path + ": the latent space has 1 dimension; the explorer shows a plane (q >= 2)");
  if (m->Y().cols() != mocap::kPose59Dim)
    throw Error(model_path + ": the model's data has " + std::to_string(m->Y().cols()) +
                " columns; the explorer draws the 59-dim pose vector");
  // A reconstruction compares a motion's own vectors with the model's rows: those must be
  // the protocol's. Heading-frame rows the page turns back itself (pose59.js).
  if (!reconstructions.empty()) model::require_world_pose_frame(*m, model_path, "explore --reconstruct");
  const mocap::Skeleton skeleton = asf.empty() ? synth::cmu_topology_skeleton() : mocap::read_asf(asf);
  mocap::check_pose59_layout(skeleton);

  // The one posterior formula (GpMapping::posterior), exported for the page.
  infer::PredictiveState post;
  m->mapping().posterior(m->X(), post.inputs, post.weights, post.Q);
  const Eigen::MatrixXd &U = post.inputs, &W = post.weights, &Q = post.Q;
  const std::string what = model_path;
  const std::string posterior = JsonObject()
                                    .add("approx", json_string(model::to_string(m->mapping().config().approx)))
                                    .add("kernel", kernel_json(m->mapping().kernel()))
                                    .add("U", json_matrix(U, what + " inputs U"))
                                    .add("W", json_matrix(W, what + " weights W"))
                                    .add("Q", json_matrix(Q, what + " Q"))
                                    .add("bias", json_vector(m->normalisation().bias, what + " data.bias"))
                                    .add("scale", json_vector(m->normalisation().scale, what + " data.scale"))
                                    .str();
  const auto& angles = mocap::pose59_angle_channels();
  const auto& dropped = mocap::pose59_dropped_channels();
  const std::string pose59 = JsonObject()
                                 .add("angle_channels", json_ints({angles.begin(), angles.end()}))
                                 .add("dropped_channels", json_ints({dropped.begin(), dropped.end()}))
                                 .add("channels", std::to_string(mocap::kCmuChannels))
                                 .add("frame", json_string(model::to_string(m->normalisation().pose_frame)))
                                 .str();
  std::vector<std::string> paths;
  for (const auto& t : trajectories)
    paths.push_back(JsonObject()
                        .add("name", json_string(std::filesystem::path(t).filename().string()))
                        .add("X", json_matrix(read_trajectory(t, q), t))
                        .str());
  for (const auto& r : reconstructions) {
    const MotionPath p = reconstruct_motion(*m, r, motion_asf);
    const std::string start = JsonObject()
                                  .add("tx", json_number(p.start.tx, r))
                                  .add("tz", json_number(p.start.tz, r))
                                  .add("ry_degrees", json_number(p.start.ry_degrees, r))
                                  .str();
    paths.push_back(JsonObject()
                        .add("name", json_string("reconstruction of " + std::filesystem::path(r).filename().string()))
                        .add("X", json_matrix(p.X, r))
                        .add("start", start)
                        .add("first_frame", "1")
                        .add("fps", json_number(p.fps, r))
                        .str());
  }
  std::string traj = "[";
  for (std::size_t i = 0; i < paths.size(); ++i) traj += (i ? "," : "") + paths[i];
  std::vector<std::string> shown = motions;
  shown.insert(shown.end(), reconstructions.begin(), reconstructions.end());
  std::string mot = "[";
  for (std::size_t i = 0; i < shown.size(); ++i) mot += (i ? "," : "") + animation_from_file(shown[i], motion_asf, 0);
  const std::string data = JsonObject()
                               .add("page", json_string("explore"))
                               .add("model", json_string(std::filesystem::path(model_path).filename().string()))
                               .add("X", json_matrix(m->X(), what + " latent.X"))
                               .add("sequences", sequences_json(*m))
                               .add("posterior", posterior)
                               .add("pose59", pose59)
                               .add("skeleton", skeleton_json(skeleton))
                               .add("trajectories", traj + "]")
                               .add("motions", mot + "]")
                               .str();
  const std::string page =
      web_page("page.html", "tclvm explore: " + std::filesystem::path(model_path).filename().string(),
               {"linalg.js", "gp.js", "pose59.js", "kinematics.js", "model_pose.js", "skeleton_view.js", "player.js",
                "explore.js"}, data);
  create_output_folder(out, "--out");
  const auto file = std::filesystem::path(out) / "explorer.html";
  write_file_atomically(file.string(), page, "HTML page");
  std::printf("wrote %s (%ld training points, q = %ld, %ld %s inputs, %zu trajector%s, %.0f kB): open it in a browser\n",
              file.string().c_str(), static_cast<long>(m->X().rows()), static_cast<long>(q), static_cast<long>(U.rows()),
              model::to_string(m->mapping().config().approx).c_str(), paths.size(), paths.size() == 1 ? "y" : "ies",
              page.size() / 1024.0);
  if (page.size() > (50u << 20))
    std::printf("note: the page is large because the posterior is expressed on %ld inputs (Q is %ld x %ld); browsers "
                "open it slowly and the variance background costs M^2 per grid point. A FITC model (tclvm train -M) "
                "keeps it small.\n",
                static_cast<long>(U.rows()), static_cast<long>(U.rows()), static_cast<long>(U.rows()));
  return 0;
}

}  // namespace tclvm::cli
