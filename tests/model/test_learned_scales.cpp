// Learned output scales (GpMappingConfig::learn_scales, GPmat's learnScales): the objective
// is the unscaled model's on Y diag(s) with s of geometric mean 1, its gradient (log scales
// included) matches finite differences on every backend, a common shift of the log scales
// changes nothing, the posterior mean does not depend on s, and the scales survive the
// model file.
#include <catch2/catch.hpp>

#include "model/latent_variable_model.h"
#include "support/backends.h"
#include "support/paths.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::model;

namespace {
// Columns of very different predictability: smooth functions of a loop, one of them buried
// in noise, so that learned scales have something to learn.
Eigen::MatrixXd columns_data(Index N) {
  std::srand(11);
  Eigen::MatrixXd Y(N, 4);
  for (Index i = 0; i < N; ++i) {
    const double t = 2 * M_PI * i / N;
    Y(i, 0) = std::cos(t);
    Y(i, 1) = std::sin(t);
    Y(i, 2) = 0.3 * std::cos(2 * t);
    Y(i, 3) = 0.8 * double(std::rand()) / RAND_MAX;
  }
  Y.rowwise() -= Y.colwise().mean();
  return Y;
}

ModelConfig config(const std::string& approx, bool learn_scales) {
  ModelConfig c;
  c.latent_dim = 2;
  c.inducing = approx == "fitc" ? 8 : 0;
  c.mapping.approx = parse_approximation(approx, "config");
  c.mapping.beta = 50;
  c.mapping.learn_scales = learn_scales;
  return c;
}

// The log scales are the last D parameters of the mapping, the last term here (no dynamics).
Eigen::VectorXd with_log_scales(const LatentVariableModel& m, const Eigen::VectorXd& a) {
  Eigen::VectorXd t = m.params();
  t.tail(a.size()) = a;
  return t;
}
}  // namespace

TEST_CASE("learned output scales: the objective is the unscaled model's on Y diag(s)", "[model][scales]") {
  const Eigen::MatrixXd Y = columns_data(30);
  for (const std::string approx : {"fitc", "full"}) {
    INFO(approx);
    LatentVariableModel m(test::cpu_backend(), config(approx, true), Y, {});
    LatentVariableModel plain(test::cpu_backend(), config(approx, false), Y, {});
    REQUIRE(m.num_params() == plain.num_params() + 4);
    CHECK(m.param_names().back() == "mapping.log scale[3]");
    // At a = 0 (s = 1) the two models agree exactly.
    CHECK(m.objective(m.params(), nullptr) == plain.objective(plain.params(), nullptr));
    // Elsewhere: the unscaled model on Y diag(s), s = exp(a - mean(a)).
    const Eigen::Vector4d a(0.7, -0.2, 0.4, -1.5);
    const Eigen::RowVectorXd s = (a.array() - a.mean()).exp().matrix().transpose();
    LatentVariableModel on_scaled(test::cpu_backend(), config(approx, false), Y * s.asDiagonal(), {});
    Eigen::VectorXd t = plain.params();
    t.head(m.X().size()) = Eigen::Map<const Eigen::VectorXd>(m.X().data(), m.X().size());  // the same X
    const double value = m.objective(with_log_scales(m, a), nullptr);
    CHECK(value == Approx(on_scaled.objective(t, nullptr)).epsilon(1e-12));
    CHECK((m.mapping().output_scales() - s).cwiseAbs().maxCoeff() < 1e-15);
    CHECK(std::abs(m.mapping().output_scales().array().log().sum()) < 1e-12);
    // A common shift of the log scales is no change (the gauge), and its gradient has no mean.
    Eigen::VectorXd g1, g2;
    const double v1 = m.objective(with_log_scales(m, a), &g1);
    const double v2 = m.objective(with_log_scales(m, a.array() + 3.0), &g2);
    CHECK(v1 == Approx(v2).epsilon(1e-12));
    CHECK((g1 - g2).cwiseAbs().maxCoeff() < 1e-8 * (1 + g1.cwiseAbs().maxCoeff()));
    CHECK(std::abs(g1.tail(4).sum()) < 1e-8 * (1 + g1.tail(4).cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("learned output scales: gradients match finite differences on every backend", "[model][scales][gradient]") {
  const Eigen::MatrixXd Y = columns_data(30);
  for (compute::Backend* b : test::test_backends()) {
    for (const std::string approx : {"fitc", "full"}) {
      INFO(b->name() << " " << approx);
      LatentVariableModel m(*b, config(approx, true), Y, {});
      Eigen::VectorXd t = m.params();
      std::srand(5);
      t += 0.05 * Eigen::VectorXd::Random(t.size());
      t.tail(4) += Eigen::Vector4d(0.6, -0.3, 0.2, -0.9);  // scales well away from 1
      GradientCheckOptions o;
      o.names = m.param_names();
      const auto r =
          check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return m.objective(th, g); }, t, o);
      INFO(r.report());
      CHECK(r.ok);
    }
  }
}

TEST_CASE("learned output scales: training learns them and the posterior mean does not depend on them",
          "[model][scales]") {
  const Eigen::MatrixXd Y = columns_data(40);
  LatentVariableModel m(test::cpu_backend(), config("fitc", true), Y, {});
  Eigen::VectorXd t = m.params();
  // The noisy column 3 is the one the latent space explains worst: minimising over the log
  // scales alone (the rest held) gives it the smallest scale, i.e. the largest variance.
  for (int it = 0; it < 200; ++it) {
    Eigen::VectorXd g;
    m.objective(t, &g);
    t.tail(4) -= 1e-3 * g.tail(4);
  }
  m.set_params(t);
  const Eigen::RowVectorXd s = m.mapping().output_scales();
  INFO(s);
  Eigen::Index lo;
  s.minCoeff(&lo);
  CHECK(lo == 3);
  CHECK(s.maxCoeff() / s.minCoeff() > 1.5);
  // The mean is linear in each column's outputs, so scaling a column and dividing its mean
  // back gives the unscaled model's mean; the variance (shared, in scaled units) is equal too.
  LatentVariableModel plain(test::cpu_backend(), config("fitc", false), Y, {});
  Eigen::VectorXd tp = t.head(plain.num_params());
  plain.set_params(tp);
  const Eigen::MatrixXd Xs = m.X().topRows(6).array() + 0.05;
  Eigen::MatrixXd mean, mean_plain, U, W, Q, U2, W2, Q2;
  Eigen::VectorXd var, var_plain;
  m.mapping().predict(m.X(), Xs, mean, var);
  plain.mapping().predict(plain.X(), Xs, mean_plain, var_plain);
  CHECK((mean - mean_plain).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((var - var_plain).cwiseAbs().maxCoeff() < 1e-12);
  m.mapping().posterior(m.X(), U, W, Q);
  plain.mapping().posterior(plain.X(), U2, W2, Q2);
  CHECK((W - W2).cwiseAbs().maxCoeff() < 1e-9 * (1 + W2.cwiseAbs().maxCoeff()));
}

TEST_CASE("learned output scales survive the model file exactly", "[model][scales][file]") {
  const auto dir = test::temp_dir("learned_scales");
  const std::string path = (dir / "s.tclvm").string();
  LatentVariableModel m(test::cpu_backend(), config("fitc", true), columns_data(24), {});
  m.set_params(with_log_scales(m, Eigen::Vector4d(0.3, -0.1, 0.2, -0.8)));
  m.save(path);
  auto l = LatentVariableModel::load(test::cpu_backend(), path);
  CHECK(l->mapping().learns_scales());
  CHECK(l->params() == m.params());
  CHECK(l->mapping().output_scales() == m.mapping().output_scales());
  Eigen::VectorXd g1, g2;
  CHECK(l->objective(l->params(), &g1) == m.objective(m.params(), &g2));
  CHECK(g1 == g2);
}

TEST_CASE("a model file's learned scales of the wrong length or not finite are refused by name", "[model][scales][file]") {
  LatentVariableModel m(test::cpu_backend(), config("fitc", true), columns_data(24), {});
  for (const Eigen::MatrixXd& bad : {Eigen::MatrixXd(Eigen::MatrixXd::Zero(3, 1)),
                                     Eigen::MatrixXd(Eigen::MatrixXd::Constant(4, 1, std::nan("")))}) {
    Archive a = m.to_archive();
    a.put("mapping.log_scales", bad);
    CHECK_THROWS_WITH(LatentVariableModel::from_archive(test::cpu_backend(), a), Catch::Contains("mapping.log_scales"));
  }
  Archive none = m.to_archive();
  none.put("mapping.learn_scales", std::int64_t(2));
  CHECK_THROWS_WITH(LatentVariableModel::from_archive(test::cpu_backend(), none), Catch::Contains("mapping.learn_scales"));
}
