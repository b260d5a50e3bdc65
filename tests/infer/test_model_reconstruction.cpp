// Reconstruction with a trained model in original units: present values come back as
// given, missing ones are predicted (better than the column means on smooth data), and
// wrong shapes, procedures and activities are errors that name them.
#include <algorithm>
#include <catch2/catch.hpp>

#include "infer/model_posterior.h"
#include "infer/model_reconstruction.h"
#include "optimise/train.h"
#include "optimise/train_config.h"
#include "support/backends.h"
#include "util/error.h"

using namespace tclvm;
using Catch::Matchers::Contains;

namespace {
// Two loops (sequences) of a smooth 1-D curve mapped to D = 8 in raw units far from 0,
// the second sampled half a step later (no duplicate frames),
Eigen::MatrixXd loops(Eigen::Index n) {
  Eigen::MatrixXd Y(2 * n, 8);
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    const double t = 2 * M_PI * ((i % n) + (i < n ? 0.0 : 0.5)) / n;
    // plus a deterministic jitter, as measured data has (noiseless data drives the learned
    // noise to where the predictive variance is lost to rounding)
    for (int d = 0; d < 8; ++d)
      Y(i, d) = 50 + 10 * d + (d + 1) * (std::sin(t + 0.4 * d) + 0.05 * std::sin(37.0 * i + 11.0 * d));
  }
  return Y;
}

// The model every backend trains: the per-frame procedure's candidates are its inducing
// points, here one every other frame of the loop. With 15 (one every 4 frames) frame 11's best
// candidate scored 237 against -10.7 at its own latent point, and from that far a start the
// first line search either fell into the data's basin or out of the data, where the mean is
// the bias and the variance the kernel's (a local optimum at 20.6): which one, the last bits
// of the gradient chose (per-frame error 1.0 or 46.8 against the bound 18.4, and 140 or 160
// training iterations broke the CPU reference as well). With 30 every start lies in its
// frame's basin: error about 1 on every backend, at 140 to 300 iterations alike.
std::unique_ptr<model::LatentVariableModel> trained_loops_model(compute::Backend& backend, const Eigen::MatrixXd& Y,
                                                                bool learn_scales = false,
                                                                const std::string& dynamics = "gp") {
  optimise::TrainConfig c;
  c.learn_scales = learn_scales;
  c.latent_dim = 2;
  c.inducing = 30;
  c.iterations = 150;
  c.dynamics = dynamics;
  auto m = c.build(backend, Y, {30, 30}, {"walk", "walk"});
  optimise::TrainOptions o = c.train_options("");
  o.lbfgs.stop_on_signal = false;
  // One NLopt run: at 150 iterations on 60 frames the model depends on where L-BFGS
  // restarts, and this test is about reconstruction, not training.
  o.lbfgs.segment_length = 0;
  optimise::train(*m, o);
  return m;
}
}  // namespace

TEST_CASE("reconstruct_with_model fills the missing entries in original units", "[infer][reconstruct]") {
  // The CPU reference (unfused FITC stages), the CPU row passes and OpenCL differ in the
  // last bits of every gradient; the reconstruction must not care.
  std::vector<std::pair<std::string, compute::Backend*>> backends = {
      {"cpu (unfused stages)", &test::unfused_cpu_backend()}, {"cpu (row passes)", &test::cpu_backend()}};
  if (compute::Backend* cl = test::opencl_backend()) backends.emplace_back("opencl", cl);
  const Eigen::MatrixXd Y = loops(30);
  const Eigen::MatrixXd test = Y.topRows(12);
  infer::Observed obs = infer::Observed::missing_columns(12, 8, {1, 5}, 4);
  for (const auto& [backend_name, backend] : backends) {
    const auto m = trained_loops_model(*backend, Y);
    for (const std::string procedure : {"authors", "per-frame", "sequence"}) {
      INFO(backend_name << ", " << procedure);
      infer::ModelReconstructionOptions ro;
      ro.procedure = infer::parse_procedure(procedure, "procedure");
      CHECK(infer::to_string(ro.procedure) == procedure);
      const infer::ModelReconstruction mr = infer::reconstruct_with_model(*m, test, obs, ro);
      const infer::Reconstruction& r = mr.result;
      CHECK(mr.activity == (procedure == "per-frame" ? "" : "walk"));
      REQUIRE(r.Y.rows() == 12);
      CHECK(r.X.cols() == 2);
      double err = 0, mean_err = 0;
      for (Eigen::Index t = 0; t < 12; ++t)
        for (Eigen::Index d = 0; d < 8; ++d) {
          if (obs.mask(t, d)) {
            CHECK(r.Y(t, d) == test(t, d));
          } else {
            err += std::abs(r.Y(t, d) - test(t, d));
            mean_err += std::abs(Y.col(d).mean() - test(t, d));
          }
        }
      INFO("error " << err << " vs the column means' " << mean_err);
      CHECK(err < 0.5 * mean_err);
    }
  }
}

TEST_CASE("reconstruct_with_model refuses wrong shapes, procedures and activities", "[infer][reconstruct]") {
  const Eigen::MatrixXd Y = loops(30);
  const auto m = trained_loops_model(test::cpu_backend(), Y);
  const Eigen::MatrixXd test = Y.topRows(12);
  infer::Observed obs = infer::Observed::missing_columns(12, 8, {1, 5}, 4);
  infer::ModelReconstructionOptions bad;
  CHECK_THROWS_WITH(infer::reconstruct_with_model(*m, Eigen::MatrixXd::Zero(3, 7), obs, bad),
                    Contains("the data has 7 columns, the model 8"));
  CHECK_THROWS_WITH(infer::reconstruct_with_model(*m, test.topRows(5), obs, bad),
                    Contains("the observed mask is 12 x 8, the data 5 x 8"));
  CHECK_THROWS_WITH(infer::parse_procedure("joint", "--reconstruction"),
                    Contains("--reconstruction 'joint': accepted authors, per-frame, sequence"));
  bad.procedure = infer::Procedure::Sequence;
  bad.activity = "run";
  CHECK_THROWS_WITH(infer::reconstruct_with_model(*m, test, obs, bad), Contains("activity 'run' is not in the model (its activities: walk)"));
}

TEST_CASE("reconstruct_with_model starts on the dynamics' path when asked, for every procedure", "[infer][reconstruct]") {
  const Eigen::MatrixXd Y = loops(30);
  const auto m = trained_loops_model(test::cpu_backend(), Y);
  const Eigen::MatrixXd test = Y.topRows(12);
  const infer::Observed obs = infer::Observed::missing_columns(12, 8, {1, 5}, 4);
  for (const auto procedure : {infer::Procedure::Authors, infer::Procedure::PerFrame, infer::Procedure::Sequence}) {
    INFO(infer::to_string(procedure));
    infer::ModelReconstructionOptions ro;
    ro.procedure = procedure;
    ro.dynamics_starts = true;
    const infer::ModelReconstruction mr = infer::reconstruct_with_model(*m, test, obs, ro);
    CHECK(mr.activity == "walk");  // per-frame too: its starts follow the walk's dynamics
    // Every start is an inducing input (a candidate), and no two neighbours are far apart
    // (the sequence variant starts from the per-frame optimum, which started there).
    if (procedure != infer::Procedure::Sequence) {
      const Eigen::MatrixXd Z = infer::model_posterior(*m).candidates;
      double worst = 0;
      for (Eigen::Index t = 0; t < 12; ++t) {
        CHECK(((Z.rowwise() - mr.result.start.row(t)).rowwise().norm().minCoeff()) == 0);
        if (t > 0) worst = std::max(worst, (mr.result.start.row(t) - mr.result.start.row(t - 1)).norm());
      }
      const double radius = (Z.rowwise() - Z.colwise().mean()).rowwise().norm().maxCoeff();
      INFO("largest step between starts " << worst << ", the inducing inputs' radius " << radius);
      CHECK(worst < radius);
    }
    double err = 0, mean_err = 0;
    for (Eigen::Index t = 4; t < 12; ++t)
      for (const Eigen::Index d : {1, 5})
        err += std::abs(mr.result.Y(t, d) - test(t, d)), mean_err += std::abs(Y.col(d).mean() - test(t, d));
    INFO("error " << err << " vs the column means' " << mean_err);
    CHECK(err < 0.5 * mean_err);
  }
  const auto still = trained_loops_model(test::cpu_backend(), Y, false, "none");
  infer::ModelReconstructionOptions ro;
  ro.procedure = infer::Procedure::PerFrame;
  ro.dynamics_starts = true;
  CHECK_THROWS_WITH(infer::reconstruct_with_model(*still, test, obs, ro),
                    Contains("the dynamics' starts need the model's dynamics"));
}

TEST_CASE("reconstruct_with_model weighs the columns by the model's learned output scales", "[infer][reconstruct][scales]") {
  const Eigen::MatrixXd Y = loops(30);
  const auto m = trained_loops_model(test::cpu_backend(), Y, true);
  const Eigen::MatrixXd test = Y.topRows(12);
  const infer::Observed obs = infer::Observed::missing_columns(12, 8, {1, 5}, 4);
  infer::ModelReconstructionOptions ro;
  ro.procedure = infer::Procedure::PerFrame;
  const infer::Reconstruction r = infer::reconstruct_with_model(*m, test, obs, ro).result;
  double err = 0, mean_err = 0;
  for (Eigen::Index t = 4; t < 12; ++t)
    for (const Eigen::Index d : {1, 5})
      err += std::abs(r.Y(t, d) - test(t, d)), mean_err += std::abs(Y.col(d).mean() - test(t, d));
  INFO("error " << err << " vs the column means' " << mean_err << "; scales " << m->mapping().output_scales());
  CHECK(err < 0.5 * mean_err);
  // The observation model scales each column by s_j w_j.
  const infer::ModelPosterior post = infer::model_posterior(*m);
  const Eigen::RowVectorXd w = Eigen::RowVectorXd::LinSpaced(8, 0.5, 2.0);
  const infer::ObservationModel om = infer::observation_model(post, w);
  CHECK((om.c - m->mapping().output_scales().cwiseProduct(w)).cwiseAbs().maxCoeff() == 0);
  CHECK_THROWS_WITH(infer::observation_model(post, Eigen::RowVectorXd::Ones(3)), Contains("3 column weights for 8 outputs"));

  // A column given a tiny scale (a huge variance) hardly moves the reconstruction when its
  // present values are wrong; at scale 1 the same error moves it.
  const auto names = m->param_names();
  const auto at = std::find(names.begin(), names.end(), "mapping.log scale[7]");
  REQUIRE(at != names.end());
  Eigen::MatrixXd wrong = test;
  wrong.col(7).array() += 40;  // about 7 of the column's standard deviations
  const auto shift = [&](double log_scale) {
    Eigen::VectorXd t = m->params();
    t[at - names.begin()] = log_scale;
    m->set_params(t);
    const Eigen::MatrixXd a = infer::reconstruct_with_model(*m, test, obs, ro).result.Y;
    const Eigen::MatrixXd b = infer::reconstruct_with_model(*m, wrong, obs, ro).result.Y;
    double moved = 0;
    for (const Eigen::Index d : {1, 5}) moved += (a.col(d) - b.col(d)).cwiseAbs().sum();
    return moved;
  };
  const double unweighted = shift(m->params()[at - names.begin()]);
  const double ignored = shift(-12);
  INFO("moved by the wrong column: " << unweighted << " at its learned scale, " << ignored << " at a tiny one");
  CHECK(ignored < 0.1 * unweighted);
}
