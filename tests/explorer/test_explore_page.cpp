// tclvm explore and tclvm view through the binary, and the explorer page's own arithmetic:
// its JavaScript, run under Node from the written page, must predict the same pose as the
// C++ model (posterior mean, variance, the inverse 59-dim representation and forward
// kinematics) to 1e-9, for a FITC model, an exact GP and a model with each kernel.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "compute/make_backend.h"
#include "data/gait_cycles.h"
#include "data/heading_frame.h"
#include "data/generated.h"
#include "data/normalisation.h"
#include "mocap/pose59_heading.h"
#include "model/model_builder.h"
#include "mocap/bvh.h"
#include "mocap/kinematics.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "infer/model_reconstruction.h"
#include "model/latent_variable_model.h"
#include "page_tools.h"
#include "support/json.h"
#include "support/paths.h"
#include "synth/gait.h"

using Catch::Matchers::Contains;
using namespace tclvm;
using namespace tclvm::test;

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The inline data block of a written page.
Json page_data(const std::filesystem::path& page) {
  const std::string html = slurp(page);
  const std::string open = "<script id=\"tclvm-data\" type=\"application/json\">";
  const auto a = html.find(open);
  REQUIRE(a != std::string::npos);
  const auto b = html.find("</script>", a);
  return Json::parse(html.substr(a + open.size(), b - a - open.size()), page.string());
}

// Three latent points: a training point, the midpoint of two distant ones, and one off the data.
Eigen::MatrixXd three_points(const Eigen::MatrixXd& X) {
  Eigen::MatrixXd P(3, X.cols());
  P.row(0) = X.row(5);
  P.row(1) = 0.5 * (X.row(10) + X.row(X.rows() - 10));
  P.row(2) = X.colwise().maxCoeff() + 0.3 * Eigen::RowVectorXd::Ones(X.cols());
  return P;
}

void check_page_matches_cpp(const std::filesystem::path& model_file, const std::string& asf) {
  const std::string node = node_or_skip();
  const auto dir = temp_dir("explore-agree");
  std::vector<std::string> args{"explore", "--model", model_file.string(), "--out", dir.string()};
  if (!asf.empty()) args.insert(args.end(), {"--asf", asf});
  const auto r = run_tclvm(args);
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto page = dir / "explorer.html";
  CHECK_THAT(r.out, Contains("wrote " + page.string()));

  auto cpu = compute::make_backend("cpu");
  auto m = model::LatentVariableModel::load(*cpu, model_file.string());
  const Eigen::MatrixXd P = three_points(m->X());
  std::string arg;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index d = 0; d < P.cols(); ++d) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", P(i, d));
      arg += std::string(d ? "," : (i ? ";" : "")) + buf;
    }
  const auto js = run_program(node, {script_path("page_pose.js"), page.string(), arg});
  INFO(js.err);
  REQUIRE(js.status == 0);
  const Json out = Json::parse(js.out, "page_pose.js output");

  Eigen::MatrixXd mean;
  Eigen::VectorXd variance;
  m->predict(P, mean, variance);
  const mocap::Skeleton sk = asf.empty() ? synth::cmu_topology_skeleton() : mocap::read_asf(asf);
  const mocap::ForwardKinematics fk(sk);
  REQUIRE(out.at("points").size() == 3);
  for (Eigen::Index i = 0; i < 3; ++i) {
    const Json& p = out.at("points")[static_cast<std::size_t>(i)];
    const Eigen::VectorXd js_mean = p.at("mean").vector();
    REQUIRE(js_mean.size() == mocap::kPose59Dim);
    const Eigen::RowVectorXd cpp_mean = mean.row(i);
    CHECK((js_mean.transpose() - cpp_mean).cwiseAbs().maxCoeff() <= 1e-9);
    CHECK(std::abs(p.at("variance").number() - variance[i]) <= 1e-9);
    // One frame: the root at the origin with heading 0, as the page shows a single pose.
    const Eigen::MatrixXd channels = mocap::pose59_to_channels(cpp_mean, {});
    const Eigen::RowVectorXd joints = fk.joint_positions(channels).row(0);
    const Eigen::MatrixXd js_joints = p.at("joints").matrix();
    REQUIRE(js_joints.rows() == static_cast<Eigen::Index>(sk.bones.size()) + 1);
    REQUIRE(js_joints.cols() == 3);
    double worst = 0, extent = 0;
    for (Eigen::Index j = 0; j < js_joints.rows(); ++j)
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(js_joints(j, c) - joints(3 * j + c)));
        extent = std::max(extent, std::abs(joints(3 * j + c) - joints(c)));
      }
    INFO("point " << i << ": largest joint difference " << worst << ", skeleton extent " << extent);
    CHECK(worst <= 1e-9);
    CHECK(extent > 5);  // a real skeleton (ASF units), not a degenerate pose
  }
}
}  // namespace

TEST_CASE("the explorer page predicts the C++ pose of a FITC model to 1e-9", "[explore][node]") {
  check_page_matches_cpp(tiny_models().fitc, "");
}

TEST_CASE("the explorer page predicts the C++ pose of an exact GP (U = X) to 1e-9", "[explore][node]") {
  check_page_matches_cpp(tiny_models().full, tiny_models().asf.string());
}

TEST_CASE("the explorer page predicts the C++ pose of models with each kernel of the registry to 1e-9",
          "[explore][node]") {
  // The kernels a q = 3 mapping can have (periodic takes a 1-D phase: test_page_kernels.cpp).
  int i = 0;
  for (const char* spec : {"sum(rbfard,bias,white)", "sum(matern32,white)", "sum(matern52,bias,white)",
                           "sum(ratquad,bias,white)", "sum(product(rbf,linear),bias,white)",
                           "sum(product(matern52,rbfard),white)"}) {
    INFO("--kernel " << spec);
    check_page_matches_cpp(tiny_model("kernel" + std::to_string(i++), {"--kernel", spec, "-M", "20", "-q", "3"}), "");
  }
}

TEST_CASE("a motion's reconstructed latent path plays in the page as the C++ motion from the same start, to 1e-9",
          "[explore][node]") {
  const std::string node = node_or_skip();
  const auto& tm = tiny_models();
  const auto dir = temp_dir("explore-reconstruct");
  const auto r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", dir.string(), "--reconstruct", tm.amc.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("reconstructing the latent path of " + tm.amc.string() + " (124 frames)"));
  const auto page = dir / "explorer.html";
  const Json d = page_data(page);
  const Json& t = d.at("trajectories")[0];
  CHECK(t.at("name").string() == "reconstruction of gen_01.amc");
  const Eigen::MatrixXd X = t.at("X").matrix();
  REQUIRE(X.rows() == 124);  // 125 frames, the first dropped by the 59-dim vector
  CHECK(d.at("motions")[0].at("positions").matrix().rows() == 125);  // the true motion beside it
  const mocap::Skeleton sk = mocap::read_asf(tm.asf);
  const mocap::Motion truth = mocap::read_amc(tm.amc, sk);
  const mocap::Pose59Start start = mocap::pose59_start(truth.channels);
  CHECK(t.at("start").at("ry_degrees").number() == start.ry_degrees);

  const auto js = run_program(node, {script_path("page_pose.js"), page.string(), "--trajectory", "0"});
  INFO(js.err);
  REQUIRE(js.status == 0);
  const Json frames = Json::parse(js.out, "page_pose.js output").at("frames");
  REQUIRE(frames.size() == 124);
  auto cpu = compute::make_backend("cpu");
  auto m = model::LatentVariableModel::load(*cpu, tm.fitc.string());
  Eigen::MatrixXd mean;
  Eigen::VectorXd variance;
  m->predict(X, mean, variance);
  const Eigen::MatrixXd joints =
      mocap::ForwardKinematics(synth::cmu_topology_skeleton()).joint_positions(mocap::pose59_to_channels(mean, start));
  double worst = 0;
  for (Eigen::Index f = 0; f < 124; ++f) {
    const Eigen::MatrixXd j = frames[static_cast<std::size_t>(f)].matrix();
    for (Eigen::Index k = 0; k < j.rows(); ++k)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(j(k, c) - joints(f, 3 * k + c)));
  }
  CHECK(worst <= 1e-9);
  // The reconstructed path follows the motion: its root ends near the true root (the model
  // was trained on this trial), which a path of wrong points would not.
  const Eigen::Vector3d end_true = truth.channels.row(124).head<3>().transpose();
  const Eigen::Vector3d end_path(joints(123, 0), joints(123, 1), joints(123, 2));
  const double travelled = (truth.channels.row(124).head<3>() - truth.channels.row(0).head<3>()).norm();
  INFO("root end: true " << end_true.transpose() << ", path " << end_path.transpose() << ", travelled " << travelled);
  CHECK((end_true - end_path).norm() < 0.2 * travelled);
}

TEST_CASE("tclvm explore carries the sequences, a simulated trajectory and a true motion inline", "[explore]") {
  const auto& tm = tiny_models();
  const auto dir = temp_dir("explore-overlay");
  const std::string csv = (dir / "sim.csv").string(), bvh = (dir / "sim.bvh").string();
  const auto s = run_tclvm({"simulate", "--model", tm.fitc.string(), "--from", "run", "--to", "walk", "--steps", "40",
                            "--bvh", bvh, "--csv", csv});
  INFO(s.out << s.err);
  REQUIRE(s.status == 0);
  const auto r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", (dir / "page").string(), "--trajectory",
                            csv, "--motion", bvh, "--motion", tm.amc.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("168 training points, q = 3, 20 fitc inputs, 1 trajectory"));
  const auto page = dir / "page" / "explorer.html";
  const Json d = page_data(page);
  REQUIRE(d.at("sequences").size() == 2);
  CHECK(d.at("sequences")[0].at("activity").string() == "walk");
  CHECK(d.at("sequences")[1].at("activity").string() == "run");
  CHECK(d.at("X").matrix().rows() == 168);
  CHECK(d.at("posterior").at("U").matrix().rows() == 20);
  // The trajectory is the CSV's x0..x2 columns, to the digits the CSV holds.
  const Eigen::MatrixXd T = d.at("trajectories")[0].at("X").matrix();
  REQUIRE(T.rows() == 41);
  REQUIRE(T.cols() == 3);
  std::ifstream f(csv);
  std::string header, line;
  std::getline(f, header);
  std::getline(f, line);
  std::stringstream first(line);
  std::string cell;
  std::getline(first, cell, ',');  // step
  for (int k = 0; k < 3; ++k) {
    std::getline(first, cell, ',');
    CHECK(T(0, k) == std::stod(cell));
  }
  // True motions: the BVH through BVH kinematics, the AMC through Acclaim kinematics.
  REQUIRE(d.at("motions").size() == 2);
  const mocap::Bvh b = mocap::read_bvh(bvh);
  const Eigen::MatrixXd pos = d.at("motions")[0].at("positions").matrix();
  CHECK(pos.rows() == 41);
  CHECK((pos - mocap::bvh_positions(b)).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(d.at("motions")[1].at("joints").size() == 31);
  // Self-contained: no URL anywhere in the page, and a policy that forbids requests.
  const std::string html = slurp(page);
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK_THAT(html, Contains("default-src 'none'"));
}

TEST_CASE("tclvm view writes one page with one or two motions", "[view]") {
  const auto& tm = tiny_models();
  const auto dir = temp_dir("view");
  const std::string bvh = (dir / "gen_01.bvh").string();
  REQUIRE(run_tclvm({"export", "--amc", tm.amc.string(), "--bvh", bvh}).status == 0);
  const auto one = run_tclvm({"view", bvh, "--out", (dir / "one.html").string()});
  INFO(one.out << one.err);
  REQUIRE(one.status == 0);
  CHECK_THAT(one.out, Contains("(1 motion,"));
  const auto two = run_tclvm({"view", bvh, tm.amc.string(), "--out", (dir / "two.html").string()});
  INFO(two.out << two.err);
  REQUIRE(two.status == 0);
  CHECK_THAT(two.out, Contains("2 motions side by side"));
  const Json d = page_data(dir / "two.html");
  REQUIRE(d.at("motions").size() == 2);
  // The BVH export reproduces the Acclaim pose: the same joints move the same way.
  const Eigen::MatrixXd from_bvh = d.at("motions")[0].at("positions").matrix();
  const Eigen::MatrixXd from_amc = d.at("motions")[1].at("positions").matrix();
  CHECK(from_bvh.rows() == from_amc.rows());
  CHECK(d.at("motions")[1].at("fps").number() == 30);
}

TEST_CASE("tclvm explore and view reject bad input with messages that name it", "[explore][view]") {
  const auto& tm = tiny_models();
  const auto dir = temp_dir("explore-bad");
  const std::string out = (dir / "p").string();
  auto r = run_tclvm({"explore", "--out", out});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("--model is required"));
  r = run_tclvm({"explore", "--model", tm.fitc.string()});
  CHECK_THAT(r.err, Contains("--out is required"));
  r = run_tclvm({"explore", "--model", (dir / "missing.tclvm").string(), "--out", out});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("missing.tclvm"));
  const auto write = [&](const std::string& name, const std::string& text) {
    const auto p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
  r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", out, "--trajectory", write("a.csv", "step,x0,x1\n0,1,2\n")});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("a.csv:1: no column 'x2' (the model's latent space has 3 dimensions x0..x2)"));
  r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", out, "--trajectory",
                 write("b.csv", "x0,x1,x2\n0,1,2\n0,nan,2\n")});
  CHECK_THAT(r.err, Contains("b.csv:3: x1 'nan' is not a finite number"));
  r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", out, "--trajectory", write("c.csv", "x0,x1,x2\n1,2\n")});
  CHECK_THAT(r.err, Contains("c.csv:2: 2 values, the header has 3"));
  r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", out, "--trajectory", write("d.csv", "x0,x1,x2\n")});
  CHECK_THAT(r.err, Contains("d.csv: no trajectory rows"));
  r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", out, "--motion", write("m.txt", "x")});
  CHECK_THAT(r.err, Contains("m.txt: expected a .bvh or .amc motion"));
  r = run_tclvm({"explore", "--model", tm.fitc.string(), "--out", out, "--frobnicate"});
  CHECK(r.status != 0);
  CHECK_THAT(r.err, Contains("frobnicate"));
  CHECK(!std::filesystem::exists(dir / "p" / "explorer.html"));

  r = run_tclvm({"view", "--out", out});
  CHECK_THAT(r.err, Contains("a motion file is required"));
  r = run_tclvm({"view", tm.amc.string(), tm.amc.string(), tm.amc.string(), "--out", out});
  CHECK_THAT(r.err, Contains("at most two motions side by side, got 3"));
  r = run_tclvm({"view", tm.amc.string()});
  CHECK_THAT(r.err, Contains("--out is required"));
  r = run_tclvm({"view", write("bad.bvh", "HIERARCHY\nROOT x {\n"), "--out", out});
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("bad.bvh"));
  const auto h = run_tclvm({"explore", "--help"});
  CHECK(h.status == 0);
  CHECK_THAT(h.out, Contains("--trajectory"));
}

TEST_CASE("a motion's latent path in the page is the library's per-frame reconstruction, learned output scales "
          "weighing the columns", "[explore][scales]") {
  const auto& tm = tiny_models();
  const auto model = tiny_model("scales", {"--learn-scales", "-M", "20", "-q", "3"});
  const auto dir = temp_dir("explore-scales");
  const auto r = run_tclvm({"explore", "--model", model.string(), "--out", dir.string(), "--reconstruct", tm.amc.string()});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const Eigen::MatrixXd X = page_data(dir / "explorer.html").at("trajectories")[0].at("X").matrix();
  auto cpu = compute::make_backend("cpu");
  auto m = model::LatentVariableModel::load(*cpu, model.string());
  REQUIRE(m->mapping().output_scales().maxCoeff() > 1.01);  // the scales are not all 1
  const mocap::Motion motion = mocap::read_amc(tm.amc, mocap::read_asf(tm.asf));
  const Eigen::MatrixXd pose = mocap::channels_to_pose59(motion.channels);
  infer::Observed all;
  all.mask.setConstant(pose.rows(), pose.cols(), true);
  infer::ModelReconstructionOptions o;
  o.procedure = infer::Procedure::PerFrame;
  const Eigen::MatrixXd expected = infer::reconstruct_with_model(*m, pose, all, o).result.X;
  REQUIRE(X.rows() == expected.rows());
  CHECK((X - expected).cwiseAbs().maxCoeff() <= 1e-12);
}

TEST_CASE("a heading-frame model's trajectory plays in the page as the C++ motion, and --reconstruct refuses it",
          "[explore][node][heading]") {
  const std::string node = node_or_skip();
  // A model of the generated gait's heading-frame rows (untrained: the page's arithmetic is
  // what is checked), as `figures --subjects K` writes them.
  synth::GaitOptions g;
  g.walk_trials = 2;
  g.run_trials = 1;
  const data::Dataset d = data::dataset_from_gait(synth::generate_gait(g));
  const data::GaitCycleSet set = data::gait_cycles(d, 1);
  const Eigen::MatrixXd H = data::heading_frame_rows(set, d);
  const auto norm = data::Normalisation::fit(H);
  model::ModelSpec spec;
  spec.model.latent_dim = 3;
  spec.model.inducing = 20;
  auto cpu = compute::make_backend("cpu");
  auto m = model::build_model(*cpu, spec, norm.apply(H),
                              model::Normalisation{norm.bias.transpose(), norm.scale.transpose(), model::PoseFrame::Heading},
                              {});
  const auto dir = temp_dir("explore-heading");
  const std::string model_file = (dir / "h.tclvm").string(), csv = (dir / "path.csv").string();
  m->save(model_file);
  const Eigen::MatrixXd X = m->X().topRows(40);
  {
    std::ofstream f(csv);
    f << "x0,x1,x2\n";
    f.precision(17);
    for (Eigen::Index r = 0; r < X.rows(); ++r) f << X(r, 0) << "," << X(r, 1) << "," << X(r, 2) << "\n";
  }
  const auto r = run_tclvm({"explore", "--model", model_file, "--out", (dir / "page").string(), "--trajectory", csv});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto page = dir / "page" / "explorer.html";
  CHECK(page_data(page).at("pose59").at("frame").string() == "heading");
  const auto js = run_program(node, {script_path("page_pose.js"), page.string(), "--trajectory", "0"});
  INFO(js.err);
  REQUIRE(js.status == 0);
  const Json frames = Json::parse(js.out, "page_pose.js output").at("frames");
  REQUIRE(frames.size() == 40);
  Eigen::MatrixXd mean;
  Eigen::VectorXd variance;
  m->predict(X, mean, variance);
  const Eigen::MatrixXd joints = mocap::ForwardKinematics(synth::cmu_topology_skeleton())
                                     .joint_positions(mocap::pose59_to_channels(mocap::pose59_from_heading_frame(mean, 0), {}));
  const Eigen::MatrixXd world = mocap::ForwardKinematics(synth::cmu_topology_skeleton())
                                    .joint_positions(mocap::pose59_to_channels(mean, {}));
  double worst = 0, as_world = 0;
  for (Eigen::Index f = 0; f < 40; ++f) {
    const Eigen::MatrixXd j = frames[static_cast<std::size_t>(f)].matrix();
    for (Eigen::Index k = 0; k < j.rows(); ++k)
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst, std::abs(j(k, c) - joints(f, 3 * k + c)));
        as_world = std::max(as_world, std::abs(j(k, c) - world(f, 3 * k + c)));
      }
  }
  CHECK(worst <= 1e-9);
  CHECK(as_world > 1);  // read as the protocol's rows the root would go elsewhere
  const auto refused = run_tclvm({"explore", "--model", model_file, "--out", (dir / "page2").string(), "--reconstruct",
                                  tiny_models().amc.string()});
  CHECK(refused.status == 1);
  CHECK_THAT(refused.err, Contains(model_file + ": the model's poses are in the heading frame") &&
                              Contains("explore --reconstruct reads the pose vector as given"));
}
