// Training the GP-LVM: a 1-D loop in the data becomes a closed loop in latent space;
// save, load and train on gives the iterates of an uninterrupted run; SIGINT checkpoints.
#include <catch2/catch.hpp>
#include <csignal>

#include "compute/make_backend.h"
#include "optimise/train.h"
#include "support/backends.h"
#include "support/paths.h"

using namespace tclvm;
using namespace tclvm::model;
using namespace tclvm::optimise;

namespace {
// Points on a circle, mapped nonlinearly to D = 10, plus noise.
Eigen::MatrixXd circle_data(Index N, unsigned seed, double noise = 0.03) {
  std::srand(seed);
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(2, 10) * 2;
  Eigen::MatrixXd Y(N, 10);
  for (Index i = 0; i < N; ++i) {
    const double t = 2 * M_PI * i / N;
    Eigen::RowVector2d z(std::cos(t), std::sin(t));
    Y.row(i) = (z * W).array().sin().matrix() + noise * Eigen::RowVectorXd::Random(10);
  }
  Y.rowwise() -= Y.colwise().mean();
  return Y;
}
// The resume tests' run: 40 points of the loop at noise 0.2 with 10 inducing points, and
// options for `iterations` in segments with checkpoints to `path`.
Eigen::MatrixXd resume_data(unsigned seed) { return circle_data(40, seed, 0.2); }
TrainOptions segmented(long iterations, long segment_length, long checkpoint_every, const std::string& path) {
  TrainOptions o;
  o.lbfgs.max_iterations = iterations;
  o.lbfgs.segment_length = segment_length;
  o.lbfgs.checkpoint_every = checkpoint_every;
  o.checkpoint_path = path;
  return o;
}
// The loop's model; the checkpoint and signal tests take 10 inducing points.
ModelConfig loop_config(Eigen::Index inducing = 20) {
  ModelConfig c;
  c.latent_dim = 2;
  c.inducing = inducing;
  c.mapping.beta = 100;
  return c;
}
}  // namespace

TEST_CASE("training recovers a closed loop in latent space", "[optimise][train]") {
  const Index N = 80;
  LatentVariableModel m(test::cpu_backend(), loop_config(), circle_data(N, 3), {});
  TrainOptions o;
  o.lbfgs.max_iterations = 300;
  o.lbfgs.stop_on_signal = false;
  const double before = m.objective(m.params(), nullptr);
  const Summary s = train(m, o);
  INFO(s.brief_report());
  CHECK(s.final_objective < before);
  // Closed loop: consecutive points (and the last and first) are close compared with the
  // loop's extent, and the loop winds once around its centre.
  const Eigen::MatrixXd& X = m.X();
  const Eigen::RowVectorXd centre = X.colwise().mean();
  double max_step = 0, extent = 0, winding = 0;
  for (Index i = 0; i < N; ++i) {
    const Index j = (i + 1) % N;
    max_step = std::max(max_step, (X.row(j) - X.row(i)).norm());
    extent = std::max(extent, (X.row(i) - centre).norm());
    const Eigen::RowVectorXd a = X.row(i) - centre, b = X.row(j) - centre;
    winding += std::atan2(a[0] * b[1] - a[1] * b[0], a.dot(b));
  }
  INFO("max step " << max_step << ", extent " << extent << ", winding " << winding / (2 * M_PI));
  CHECK(max_step < 0.5 * extent);
  CHECK(std::abs(std::abs(winding) - 2 * M_PI) < 0.5);
}

TEST_CASE("a saved and reloaded model trains on exactly as an uninterrupted run", "[optimise][train][resume]") {
  const auto dir = test::temp_dir("resume");
  const std::string ckpt = (dir / "ckpt.tclvm").string();
  const Eigen::MatrixXd Y = resume_data(5);
  const ModelConfig c = loop_config(10);
  TrainOptions o = segmented(30, 10, 20, ckpt);
  o.lbfgs.stop_on_signal = false;
  LatentVariableModel full(test::cpu_backend(), c, Y, {});
  const Summary sf = train(full, o);  // writes ckpt at iteration 20
  INFO(sf.brief_report());
  REQUIRE(sf.iterations == 30);
  auto resumed = LatentVariableModel::load(test::cpu_backend(), ckpt);
  REQUIRE(resumed->training.iterations == 20);
  o.checkpoint_path = (dir / "ckpt2.tclvm").string();
  const Summary s = train(*resumed, o);
  INFO(s.brief_report());
  CHECK(s.iterations == 30);
  CHECK(resumed->params() == full.params());
}

TEST_CASE("SIGINT writes a loadable checkpoint and stops training", "[optimise][train][signal]") {
  const auto dir = test::temp_dir("sigint");
  const std::string ckpt = (dir / "int.tclvm").string();
  const ModelConfig c = loop_config(10);
  LatentVariableModel m(test::cpu_backend(), c, circle_data(40, 6), {});
  TrainOptions o;
  o.lbfgs.max_iterations = 200;
  o.checkpoint_path = ckpt;
  const Summary s = train(m, o, [](const Progress& p) {
    if (p.iteration == 5) std::raise(SIGINT);
  });
  CHECK(s.interrupted);
  CHECK(s.iterations == 5);
  auto l = LatentVariableModel::load(test::cpu_backend(), ckpt);
  CHECK(l->training.iterations == 5);
  CHECK(l->training.termination == "SIGNAL");
  CHECK(l->params() == m.params());
}

TEST_CASE("SIGINT mid-segment, then resume, is exactly the uninterrupted run", "[optimise][train][signal][resume]") {
  const auto dir = test::temp_dir("sigint_exact");
  const std::string ckpt = (dir / "int.tclvm").string();
  const Eigen::MatrixXd Y = resume_data(8);
  const ModelConfig c = loop_config(10);
  TrainOptions o = segmented(40, 10, 10, (dir / "full.tclvm").string());
  LatentVariableModel full(test::cpu_backend(), c, Y, {});
  const Summary sf = train(full, o);
  REQUIRE(sf.iterations == 40);

  LatentVariableModel m(test::cpu_backend(), c, Y, {});
  o.checkpoint_path = ckpt;
  long last_seen = 0;
  const Summary si = train(m, o, [&](const Progress& p) {
    last_seen = p.iteration;
    if (p.iteration == 25) std::raise(SIGINT);
  });
  INFO(si.brief_report());
  REQUIRE(si.interrupted);
  CHECK(si.interrupted_at == 25);
  CHECK(si.iterations == 20);  // the state where the interrupted segment began
  CHECK_THAT(si.message, Catch::Contains("kept the state at iteration 20"));
  auto resumed = LatentVariableModel::load(test::cpu_backend(), ckpt);
  CHECK(resumed->training.iterations == 20);
  CHECK(resumed->training.termination == "SIGNAL");
  long evaluations = 0;
  const Summary sr = train(*resumed, o, [&](const Progress&) { ++evaluations; });
  INFO(sr.brief_report());
  CHECK(sr.iterations == 40);
  CHECK(evaluations == 20);  // no extra iteration
  CHECK(resumed->params() == full.params());
  CHECK(sr.final_objective == sf.final_objective);
}
