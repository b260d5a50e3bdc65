// The GP-LVM objective: gradients of every parameter group (FITC free and tied inducing
// points, the exact GP), the inducing-frame rule, initialisation, prediction, and the
// model file (exact round trip; truncated, corrupt and newer files rejected).
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "compute/make_backend.h"
#include "model/latent_variable_model.h"
#include "model/model_builder.h"
#include "support/backends.h"
#include "support/paths.h"
#include "support/python.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::model;

namespace {
Eigen::MatrixXd loop_data(Index N, Index D, unsigned seed) {
  std::srand(seed);
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(3, D);
  Eigen::MatrixXd Y(N, D);
  for (Index i = 0; i < N; ++i) {
    const double t = 2 * M_PI * i / N;
    Eigen::RowVector3d z(std::cos(t), std::sin(t), std::cos(2 * t) * 0.3);
    Y.row(i) = (z * W).array().tanh().matrix() + 0.02 * Eigen::RowVectorXd::Random(D);
  }
  Y.rowwise() -= Y.colwise().mean();
  return Y;
}
ModelConfig config(const std::string& approx, bool tie, Index M) {
  ModelConfig c;
  c.latent_dim = 2;
  c.inducing = M;
  c.tie_inducing = tie;
  c.mapping.approx = parse_approximation(approx, "config");
  c.mapping.beta = 50;
  return c;
}
void check_model_gradient(LatentVariableModel& m) {
  // Move off the PCA point and the default kernel so no gradient is trivially zero.
  Eigen::VectorXd t = m.params();
  std::srand(4);
  t += 0.05 * Eigen::VectorXd::Random(t.size());
  GradientCheckOptions o;
  o.names = m.param_names();
  const auto r = check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return m.objective(th, g); }, t, o);
  INFO(r.report());
  CHECK(r.ok);
}
}  // namespace

TEST_CASE("default inducing frames are round(linspace(1, N, M)) made 0-based", "[model]") {
  const auto idx = default_inducing_frames(2613, 100);
  REQUIRE(idx.size() == 100);
  CHECK(idx.front() == 0);
  CHECK(idx.back() == 2612);
  CHECK(idx[1] == 26);  // round(1 + 2612/99) = round(27.38) = 27 -> 26
  CHECK(default_inducing_frames(5, 2) == std::vector<Index>{0, 4});
  CHECK(default_inducing_frames(4, 3) == std::vector<Index>{0, 2, 3});  // 2.5 rounds up, as MATLAB
  CHECK_THROWS_WITH(default_inducing_frames(5, 6), Catch::Contains("M = 6"));
}

TEST_CASE("per-activity inducing frames split M over the activities, evenly within each", "[model]") {
  // 12 walk frames, then 4 run frames, then 4 more walk frames: M = 6 gives each activity 3,
  // spaced over its own frames in the data's order (walks 0..11 and 16..19 as one list).
  std::vector<std::string> a(20, "walk");
  for (int i = 12; i < 16; ++i) a[i] = "run";
  CHECK(per_activity_inducing_frames(a, 6) == std::vector<Index>{0, 8, 12, 14, 15, 19});
  // Against evenly spaced frames, which give the 4 run frames 1 of 6.
  const auto runs = [&](const std::vector<Index>& idx) {
    return std::count_if(idx.begin(), idx.end(), [&](Index i) { return a[i] == "run"; });
  };
  CHECK(runs(default_inducing_frames(20, 6)) == 1);
  CHECK(runs(per_activity_inducing_frames(a, 6)) == 3);
  // An odd M: the activity seen first takes the extra point.
  CHECK(runs(per_activity_inducing_frames(a, 7)) == 3);
  // An activity shorter than its share keeps all its frames and passes the rest on.
  const auto many = per_activity_inducing_frames(a, 14);
  CHECK(runs(many) == 4);
  CHECK(many.size() == 14);
  CHECK(std::adjacent_find(many.begin(), many.end()) == many.end());
  CHECK(per_activity_inducing_frames(a, 20).size() == 20);
  // One activity: the evenly spaced frames.
  CHECK(per_activity_inducing_frames(std::vector<std::string>(20, "walk"), 6) == default_inducing_frames(20, 6));
  CHECK_THROWS_WITH(per_activity_inducing_frames(a, 21), Catch::Contains("M = 21"));
  CHECK_THROWS_WITH(per_activity_inducing_frames(a, 0), Catch::Contains("M = 0"));
}

TEST_CASE("a model with per-activity inducing frames ties them there and keeps the choice in its file",
          "[model][file]") {
  const Eigen::MatrixXd Y = loop_data(40, 3, 9);
  ModelSpec spec;
  spec.model = config("fitc", true, 6);
  spec.model.inducing_placement = InducingPlacement::PerActivity;
  const std::vector<Sequence> seqs = make_sequences({30, 10}, {"walk", "run"});
  auto m = build_model(test::cpu_backend(), spec, Y, {}, seqs);
  std::vector<std::string> a(40, "walk");
  for (int i = 30; i < 40; ++i) a[i] = "run";
  CHECK(m->mapping().tied_indices() == per_activity_inducing_frames(a, 6));
  CHECK(m->mapping().tied_indices() != default_inducing_frames(40, 6));
  check_model_gradient(*m);
  const auto dir = test::temp_dir("model_placement");
  const std::string path = (dir / "m.tclvm").string();
  m->save(path);
  auto l = LatentVariableModel::load(test::cpu_backend(), path);
  CHECK(l->config().inducing_placement == InducingPlacement::PerActivity);
  CHECK(l->mapping().tied_indices() == m->mapping().tied_indices());
  // Free inducing points start at the same frames.
  spec.model.tie_inducing = false;
  auto f = build_model(test::cpu_backend(), spec, Y, {}, seqs);
  for (Index j = 0; j < 6; ++j) CHECK(f->mapping().Z().row(j) == f->X().row(l->mapping().tied_indices()[j]));
  // With one activity there is nothing to split by; without any the placement cannot be made,
  // and explicit frames are checked.
  CHECK_THROWS_WITH(build_model(test::cpu_backend(), spec, Y, {}, make_sequences({30, 10}, {"walk", "walk"})),
                    Catch::Contains("at least two") && Catch::Contains("every frame here is 'walk'"));
  CHECK_THROWS_WITH(LatentVariableModel(test::cpu_backend(), spec.model, Y, {}), Catch::Contains("needs the frames' activities"));
  ModelConfig c = config("fitc", true, 3);
  c.inducing_frames = {0, 5, 5};
  CHECK_THROWS_WITH(LatentVariableModel(test::cpu_backend(), c, Y, {}), Catch::Contains("not an ascending frame"));
  c.inducing_frames = {0, 5};
  CHECK_THROWS_WITH(LatentVariableModel(test::cpu_backend(), c, Y, {}), Catch::Contains("2 inducing frames given for M = 3"));
  // An unknown placement in a file is named with the record.
  Archive ar = m->to_archive();
  ar.put("model.inducing_placement", std::string("nearest"));
  ar.save(path);
  CHECK_THROWS_WITH(LatentVariableModel::load(test::cpu_backend(), path),
                    Catch::Contains("record 'model.inducing_placement'") && Catch::Contains("accepted spaced, per-activity"));
}

TEST_CASE("FITC model gradients, tied inducing points", "[model][gradient]") {
  LatentVariableModel m(test::cpu_backend(), config("fitc", true, 7), loop_data(30, 4, 1), {});
  check_model_gradient(m);
}

TEST_CASE("FITC model gradients, free inducing points", "[model][gradient]") {
  LatentVariableModel m(test::cpu_backend(), config("fitc", false, 6), loop_data(30, 4, 2), {});
  check_model_gradient(m);
}

TEST_CASE("exact GP model gradients", "[model][gradient]") {
  LatentVariableModel m(test::cpu_backend(), config("full", true, 0), loop_data(25, 3, 3), {});
  check_model_gradient(m);
}

TEST_CASE("PCA initialisation has unit-variance, uncorrelated columns", "[model]") {
  const Eigen::MatrixXd Y = loop_data(60, 5, 5);
  const Eigen::MatrixXd X = pca_latent(Y, 2);
  const Eigen::MatrixXd C = X.transpose() * X / 59.0;
  CHECK((C - Eigen::MatrixXd::Identity(2, 2)).cwiseAbs().maxCoeff() < 1e-10);
  // Fewer rows than columns: found through the N x N Gram matrix, the same principal
  // components as the D x D scatter gives (compared with the SVD of the centred data).
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(12, 300);
  W.col(7) *= 30;  // a leading direction well apart from the rest
  const Eigen::MatrixXd Xw = pca_latent(W, 3);
  const Eigen::MatrixXd Wc = W.rowwise() - W.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Wc, Eigen::ComputeThinU | Eigen::ComputeThinV);
  for (Eigen::Index k = 0; k < 3; ++k) {
    Eigen::VectorXd v = svd.matrixV().col(k);
    Eigen::Index imax;
    v.cwiseAbs().maxCoeff(&imax);
    if (v[imax] < 0) v = -v;
    const Eigen::VectorXd expect = Wc * v / (svd.singularValues()[k] / std::sqrt(11.0));
    CHECK((Xw.col(k) - expect).cwiseAbs().maxCoeff() < 1e-8);
  }
  // Rank 1 data asked for 2 components: finite, the first the data's own line.
  const Eigen::MatrixXd R1 = Eigen::VectorXd::LinSpaced(4, 0, 3) * Eigen::RowVectorXd::LinSpaced(9, 1, 2);
  const Eigen::MatrixXd X1 = pca_latent(R1, 2);
  CHECK(X1.allFinite());
  const Eigen::VectorXd line = Eigen::VectorXd::LinSpaced(4, -1.5, 1.5) / std::sqrt(5.0 / 3.0);
  CHECK((X1.col(0) - line).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(random_latent(10, 2, 3) == random_latent(10, 2, 3));
  CHECK(random_latent(10, 2, 3) != random_latent(10, 2, 4));
}

TEST_CASE("prediction at the training points reproduces the data, in original units", "[model]") {
  const Eigen::MatrixXd Y = loop_data(40, 3, 6);
  Normalisation n{Eigen::Vector3d(1, -2, 3), Eigen::Vector3d(2, 0.5, 4)};
  ModelConfig c = config("full", true, 0);
  c.mapping.beta = 1e4;
  LatentVariableModel m(test::cpu_backend(), c, Y, n);
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  m.predict(m.X(), mean, var);
  const Eigen::MatrixXd raw = (Y.array().rowwise() / n.scale.transpose().array()).rowwise() + n.bias.transpose().array();
  // The white term (variance exp(-2)) smooths like noise, so the fit is close, not exact.
  CHECK((mean - raw).cwiseAbs().maxCoeff() < 0.2);
  CHECK(var.minCoeff() > 0);
  // FITC with Z at all training points predicts like the exact GP.
  ModelConfig cf = config("fitc", true, 40);
  cf.mapping.beta = 1e4;
  LatentVariableModel mf(test::cpu_backend(), cf, Y, n);
  Eigen::MatrixXd meanf;
  Eigen::VectorXd varf;
  const Eigen::MatrixXd Xs = m.X().topRows(5).array() + 0.1;
  m.predict(Xs, mean, var);
  mf.predict(Xs, meanf, varf);
  CHECK((mean - meanf).cwiseAbs().maxCoeff() < 0.05);
  // The closed form posterior (W, Q on inputs U) gives the same prediction as predict().
  for (LatentVariableModel* mm : {&m, &mf}) {
    Eigen::MatrixXd U, W, Q, mean2, meanN;
    Eigen::VectorXd var2;
    mm->mapping().posterior(mm->X(), U, W, Q);
    mm->mapping().predict(mm->X(), Xs, meanN, var2);
    Eigen::MatrixXd Ksu(Xs.rows(), U.rows());
    const double iw = std::exp(mm->mapping().kernel().params()[0]), rv = std::exp(mm->mapping().kernel().params()[1]);
    const double bias = std::exp(mm->mapping().kernel().params()[2]), white = std::exp(mm->mapping().kernel().params()[3]);
    for (Index i = 0; i < Xs.rows(); ++i)
      for (Index j = 0; j < U.rows(); ++j) Ksu(i, j) = rv * std::exp(-0.5 * iw * (Xs.row(i) - U.row(j)).squaredNorm()) + bias;
    const Eigen::MatrixXd mean_cf = Ksu * W;
    const Eigen::VectorXd var_cf = (rv + bias + white) - (Ksu * Q).cwiseProduct(Ksu).rowwise().sum().array();
    CHECK((mean_cf - meanN).cwiseAbs().maxCoeff() < 1e-8);
    CHECK((var_cf - var2).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("model files round-trip exactly and reject bad files", "[model][file]") {
  const auto dir = test::temp_dir("model_file");
  const std::string path = (dir / "m.tclvm").string();
  Normalisation n{Eigen::VectorXd::LinSpaced(4, 0, 1), Eigen::VectorXd::LinSpaced(4, 1, 2)};
  LatentVariableModel m(test::cpu_backend(), config("fitc", false, 5), loop_data(20, 4, 7), n);
  Eigen::VectorXd t = m.params();
  t += 0.01 * Eigen::VectorXd::Random(t.size());
  m.set_params(t);
  m.training.iterations = 17;
  m.training.objective = 3.25;
  m.save(path);
  auto l = LatentVariableModel::load(test::cpu_backend(), path);
  CHECK(l->params() == m.params());
  CHECK(l->X() == m.X());
  CHECK(l->Y() == m.Y());
  CHECK(l->normalisation().scale == n.scale);
  CHECK(l->training.iterations == 17);
  CHECK(l->param_names() == m.param_names());
  Eigen::VectorXd g1, g2;
  CHECK(l->objective(l->params(), &g1) == m.objective(m.params(), &g2));
  CHECK(g1 == g2);

  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto write = [&](const std::string& name, const std::string& b) {
    const std::string p = (dir / name).string();
    std::ofstream(p, std::ios::binary) << b;
    return p;
  };
  CHECK_THROWS_WITH(Archive::load(write("trunc.tclvm", bytes.substr(0, bytes.size() - 100))),
                    Catch::Contains("truncated"));
  CHECK_THROWS_WITH(Archive::load(write("short.tclvm", bytes.substr(0, 12))), Catch::Contains("truncated"));
  std::string corrupt = bytes;
  corrupt[bytes.size() / 2] ^= 0x5a;
  CHECK_THROWS_WITH(Archive::load(write("corrupt.tclvm", corrupt)), Catch::Contains("checksum"));
  std::string newer = bytes;
  newer[8] = 2;  // version field (little-endian u32 after the magic)
  CHECK_THROWS_WITH(Archive::load(write("newer.tclvm", newer)), Catch::Contains("newer"));
  CHECK_THROWS_WITH(Archive::load(write("other.tclvm", "hello world, not a model")), Catch::Contains("not a tclvm model"));
  CHECK_THROWS_WITH(Archive::load((dir / "missing.tclvm").string()), Catch::Contains("cannot open"));
}

TEST_CASE("tools/tclvm_model.py reads a model file with numpy alone", "[model][file][python]") {
  // python3 on PATH may lack numpy (a pyenv one does here): find one that has it.
  const auto py = test::python_with("numpy");
  if (!py) TCLVM_SKIP("no python3 with numpy");
  const auto dir = test::temp_dir("python_reader");
  const std::string path = (dir / "m.tclvm").string();
  LatentVariableModel m(test::cpu_backend(), config("fitc", true, 4), loop_data(12, 3, 8), {});
  m.save(path);
  // The reader prints X and checks the checksum; compare the sum it computes with ours.
  const std::string script = (dir / "check.py").string();
  {
    std::ofstream s(script);
    // The reader's folder by absolute path: the test may run from any directory.
    const std::string tools = (std::filesystem::path(TCLVM_SOURCE_DIR) / "tools").string();
    s << "import sys\nsys.path.insert(0, '" << tools << "')\nimport tclvm_model\n"
         "m = tclvm_model.load(sys.argv[1])\n"
         "print(repr(float(m['latent.X'].sum())), m['latent.X'].shape[0], m['latent.X'].shape[1], m['mapping.approx'])\n";
  }
  const std::string out = (dir / "out.txt").string();
  REQUIRE(std::system((*py + " " + script + " " + path + " > " + out).c_str()) == 0);
  std::ifstream in(out);
  double sum;
  long rows, cols;
  std::string approx;
  in >> sum >> rows >> cols >> approx;
  CHECK(sum == Approx(m.X().sum()).epsilon(1e-15));
  CHECK(rows == 12);
  CHECK(cols == 2);
  CHECK(approx == "fitc");
  // A corrupt file is refused by the reader too.
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  bytes[bytes.size() / 2] ^= 1;
  std::ofstream((dir / "bad.tclvm").string(), std::ios::binary) << bytes;
  CHECK(std::system((*py + " " + script + " " + (dir / "bad.tclvm").string() + " > /dev/null 2>&1").c_str()) != 0);
}
