// The GPDM dynamics prior: gradients (X and hyperparameters, exact and FITC, tied and free
// inducing inputs, one and several sequences and activities), sequence boundaries, the
// independence of activities, and agreement of the backends.
#include <catch2/catch.hpp>

#include <random>

#include "priors/gpdm_prior.h"
#include "support/backends.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::model;

namespace {
Eigen::VectorXd none;  // the parameter gradient of a value-only evaluation

// Smooth latent trajectories (a noisy circle per sequence) so the dynamics GP has structure.
Eigen::MatrixXd trajectories(const std::vector<Index>& lengths, Index q, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 0.05);
  Index N = 0;
  for (Index l : lengths) N += l;
  Eigen::MatrixXd X(N, q);
  Index r = 0;
  for (std::size_t s = 0; s < lengths.size(); ++s)
    for (Index t = 0; t < lengths[s]; ++t, ++r)
      for (Index d = 0; d < q; ++d)
        X(r, d) = std::cos(0.4 * t + 1.3 * d + 0.7 * s) * (1 + 0.2 * s) + n(rng);
  return X;
}

DynamicsConfig small_config(const std::string& approx, bool tie, Index M) {
  DynamicsConfig c;
  c.approx = parse_approximation(approx, "small_config");
  c.tie_inducing = tie;
  c.inducing = M;
  // Away from the protocol's near-white start so the RBF part matters in the gradient.
  c.inverse_width = 0.8;
  c.rbf_variance = 0.5;
  c.white_variance = 0.1;
  return c;
}

void check_prior_gradient(GpdmPrior& prior, const Eigen::MatrixXd& X) {
  const Index nx = X.size(), np = prior.num_params();
  Eigen::VectorXd theta(nx + np);
  theta << X.reshaped(), prior.params();
  auto f = [&](const Eigen::VectorXd& th, Eigen::VectorXd* g) {
    const Eigen::MatrixXd Xt = th.head(nx).reshaped(X.rows(), X.cols());
    prior.set_params(th.tail(np));
    if (!g) return prior.evaluate(Xt, nullptr, none);
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(X.rows(), X.cols());
    Eigen::VectorXd dp(np);
    const double v = prior.evaluate(Xt, &dX, dp);
    g->resize(nx + np);
    *g << dX.reshaped(), dp;
    return v;
  };
  GradientCheckOptions o;
  o.relative_tolerance = 1e-4;
  const auto r = check_gradient(f, theta, o);
  INFO(r.report());
  CHECK(r.ok);
}
}  // namespace

TEST_CASE("GPDM prior gradients match finite differences", "[priors][gpdm][gradient]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {9, 7, 8};
  const Eigen::MatrixXd X = trajectories(lengths, 2, 1);
  SECTION("exact GP, one activity") {
    GpdmPrior p(cpu, small_config("full", true, 0), make_sequences(lengths, {"walk", "walk", "walk"}), X);
    check_prior_gradient(p, X);
  }
  SECTION("FITC, tied inducing inputs, two activities, differences") {
    GpdmPrior p(cpu, small_config("fitc", true, 5), make_sequences(lengths, {"walk", "run", "walk"}), X);
    check_prior_gradient(p, X);
  }
  SECTION("FITC, free inducing inputs, absolute outputs") {
    auto c = small_config("fitc", false, 4);
    c.difference = false;
    GpdmPrior p(cpu, c, make_sequences(lengths, {"walk", "run", "run"}), X);
    CHECK(p.num_params() == 2 * (4 * 2 + 3));  // per activity: Z (4x2) + rbf(2) + white(1)
    check_prior_gradient(p, X);
  }
}

TEST_CASE("GPDM holds beta, and without learn_hyperparameters the kernel, out of its parameters", "[priors][gpdm]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {9, 7, 8};
  const Eigen::MatrixXd X = trajectories(lengths, 2, 1);
  auto c = small_config("fitc", false, 4);
  const auto seqs = make_sequences(lengths, {"walk", "run", "run"});
  GpdmPrior learned(cpu, c, seqs, X);
  c.learn_hyperparameters = false;
  GpdmPrior fixed(cpu, c, seqs, X);
  // Learned: Z and the kernel's three per activity; fixed: Z only; beta in neither.
  CHECK(learned.num_params() == 2 * (4 * 2 + 3));
  REQUIRE(fixed.num_params() == 2 * (4 * 2));
  for (const auto& n : learned.param_names()) CHECK(n.find("beta") == std::string::npos);
  for (const auto& n : fixed.param_names()) CHECK(n.find("Z[") != std::string::npos);
  CHECK_THAT(fixed.param_names().front(), Catch::EndsWith(".Z[0,0]"));
  CHECK_THAT(learned.param_names().back(), Catch::EndsWith(".log white.variance"));
  // The held values stay where set_params cannot reach them; the free ones round-trip.
  Eigen::VectorXd theta = fixed.params();
  theta.array() += 0.01;
  fixed.set_params(theta);
  CHECK(fixed.params() == theta);
  CHECK(fixed.activity_mapping("run").kernel().params() == learned.activity_mapping("run").kernel().params());
  check_prior_gradient(fixed, X);
}

TEST_CASE("GPDM pairs never cross a sequence boundary", "[priors][gpdm]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {5, 4};
  const Eigen::MatrixXd X = trajectories(lengths, 2, 2);
  GpdmPrior p(cpu, small_config("full", true, 0), make_sequences(lengths, {"walk", "walk"}), X);
  const auto& pairs = p.activity_pairs("walk");
  REQUIRE(pairs.size() == 4 + 3);
  for (const auto& [in, out] : pairs) {
    CHECK(out == in + 1);
    CHECK(in != 4);  // the last frame of the first sequence is never an input
  }
}

TEST_CASE("Two activities give exactly the sum of their separate priors", "[priors][gpdm]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {8, 6};
  const Eigen::MatrixXd X = trajectories(lengths, 3, 3);
  for (const std::string approx : {"full", "fitc"}) {
    const auto c = small_config(approx, true, 4);
    GpdmPrior both(cpu, c, make_sequences(lengths, {"walk", "run"}), X);
    GpdmPrior first(cpu, c, make_sequences({8}, {"walk"}), X.topRows(8));
    GpdmPrior second(cpu, c, make_sequences({6}, {"run"}), X.bottomRows(6));
    const double sum = first.evaluate(X.topRows(8), nullptr, none) +
                       second.evaluate(X.bottomRows(6), nullptr, none);
    CHECK(both.evaluate(X, nullptr, none) == Approx(sum).epsilon(1e-12));
  }
}

TEST_CASE("One activity's hyperparameters get no gradient from the other's data", "[priors][gpdm]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {8, 6};
  Eigen::MatrixXd X = trajectories(lengths, 2, 4);
  GpdmPrior p(cpu, small_config("full", true, 0), make_sequences(lengths, {"walk", "run"}), X);
  const auto names = p.param_names();
  Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(X.rows(), 2);
  Eigen::VectorXd g1(p.num_params()), g2(p.num_params());
  p.evaluate(X, &dX, g1);
  X.bottomRows(6) *= 1.7;  // change only the run's data
  dX.setZero();
  p.evaluate(X, &dX, g2);
  for (std::size_t i = 0; i < names.size(); ++i) {
    INFO(names[i]);
    REQUIRE((names[i].rfind("walk.", 0) == 0 || names[i].rfind("run.", 0) == 0));
    if (names[i].rfind("walk.", 0) == 0) CHECK(g1[i] == g2[i]);
    else CHECK(g1[i] != g2[i]);
  }
}

TEST_CASE("GPDM prior agrees on the OpenCL and CPU backends", "[priors][gpdm][opencl]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(cl);
  const std::vector<Index> lengths = {20, 15, 11};
  const Eigen::MatrixXd X = trajectories(lengths, 3, 5);
  const auto seqs = make_sequences(lengths, {"walk", "run", "walk"});
  for (const std::string approx : {"full", "fitc"}) {
    const auto c = small_config(approx, true, 7);
    GpdmPrior a(test::cpu_backend(), c, seqs, X), b(*cl, c, seqs, X);
    Eigen::MatrixXd dXa = Eigen::MatrixXd::Zero(X.rows(), 3), dXb = dXa;
    Eigen::VectorXd ga(a.num_params()), gb(b.num_params());
    const double va = a.evaluate(X, &dXa, ga), vb = b.evaluate(X, &dXb, gb);
    CHECK(vb == Approx(va).epsilon(1e-10));
    CHECK((dXa - dXb).norm() <= 1e-9 * dXa.norm());
    CHECK((ga - gb).norm() <= 1e-9 * ga.norm());
  }
}

TEST_CASE("GPDM prior save/load round trip and bad input", "[priors][gpdm]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {8, 6};
  const Eigen::MatrixXd X = trajectories(lengths, 2, 6);
  GpdmPrior p(cpu, small_config("fitc", false, 3), make_sequences(lengths, {"walk", "run"}), X);
  Eigen::VectorXd th = p.params();
  th.array() += 0.01;
  p.set_params(th);
  Archive ar;
  p.save(ar);
  auto q = GpdmPrior::load(cpu, ar, X);
  CHECK((q->params() - p.params()).norm() == 0.0);
  CHECK(q->evaluate(X, nullptr, none) == p.evaluate(X, nullptr, none));
  CHECK_THROWS_WITH(GpdmPrior(cpu, small_config("full", true, 0), make_sequences({20}, {"walk"}), X),
                    Catch::Contains("outside"));
  CHECK_THROWS_WITH(p.activity_mapping("jump"), Catch::Contains("walk, run"));
}

namespace {
// k(A, B) of the dynamics kernel sum(rbf, white) between distinct points: the white part
// is zero off the training inputs (GPmat's whiteKernCompute with two arguments).
Eigen::MatrixXd rbf_cross(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double inverse_width,
                          double variance) {
  Eigen::MatrixXd K(A.rows(), B.rows());
  for (Index i = 0; i < A.rows(); ++i)
    for (Index j = 0; j < B.rows(); ++j)
      K(i, j) = variance * std::exp(-0.5 * inverse_width * (A.row(i) - B.row(j)).squaredNorm());
  return K;
}
}  // namespace

TEST_CASE("GPDM predict_next is the exact GP's posterior over one activity's pairs", "[priors][gpdm][predict]") {
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {12, 9, 10};
  const Eigen::MatrixXd X = trajectories(lengths, 2, 6);
  // Points near the trajectories, but none of them a training input.
  const Eigen::MatrixXd Xt = X.topRows(5).array() + 0.05;
  for (bool difference : {true, false}) {
    INFO("difference " << difference);
    auto c = small_config("full", true, 0);
    c.difference = difference;
    GpdmPrior p(cpu, c, make_sequences(lengths, {"walk", "run", "walk"}), X);
    for (const std::string activity : {"walk", "run"}) {
      INFO(activity);
      // By hand: inputs x[t] and outputs x[t+1] (minus x[t]) over the activity's pairs.
      const auto& pairs = p.activity_pairs(activity);
      Eigen::MatrixXd Xin(pairs.size(), 2), Xout(pairs.size(), 2);
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        Xin.row(i) = X.row(pairs[i].first);
        Xout.row(i) = X.row(pairs[i].second);
        if (difference) Xout.row(i) -= X.row(pairs[i].first);
      }
      Eigen::MatrixXd K = rbf_cross(Xin, Xin, c.inverse_width, c.rbf_variance);
      K.diagonal().array() += c.white_variance + 1 / c.beta;
      const Eigen::MatrixXd Ks = rbf_cross(Xt, Xin, c.inverse_width, c.rbf_variance);
      const Eigen::LLT<Eigen::MatrixXd> llt(K);
      Eigen::MatrixXd mean_by_hand = Ks * llt.solve(Xout);
      if (difference) mean_by_hand += Xt;
      const Eigen::VectorXd var_by_hand =
          (c.rbf_variance + c.white_variance) - (Ks * llt.solve(Ks.transpose())).diagonal().array();

      Eigen::MatrixXd mean;
      Eigen::VectorXd var;
      p.predict_next(activity, X, Xt, mean, var);
      REQUIRE(mean.rows() == Xt.rows());
      REQUIRE(mean.cols() == 2);
      CHECK((mean - mean_by_hand).cwiseAbs().maxCoeff() < 1e-10);
      CHECK((var - var_by_hand).cwiseAbs().maxCoeff() < 1e-10);
    }
  }
}

TEST_CASE("GPDM predict_next and posterior agree for FITC dynamics", "[priors][gpdm][predict]") {
  // Simulation and reconstruction use posterior(); predict_next must give the same answer.
  auto& cpu = test::cpu_backend();
  const std::vector<Index> lengths = {14, 11};
  const Eigen::MatrixXd X = trajectories(lengths, 3, 7);
  GpdmPrior p(cpu, small_config("fitc", true, 6), make_sequences(lengths, {"walk", "walk"}), X);
  const Eigen::MatrixXd Xt = X.middleRows(3, 4).array() - 0.03;
  Eigen::MatrixXd U, W, Q, mean;
  Eigen::VectorXd var;
  p.posterior("walk", X, U, W, Q);
  p.predict_next("walk", X, Xt, mean, var);
  const auto& k = p.activity_mapping("walk").kernel();
  auto Ud = cpu.upload(U);
  auto Xd = cpu.upload(Xt);
  auto Kd = cpu.allocate(Xt.rows(), U.rows());
  k.cross(cpu, Xd, Ud, Kd);
  auto dd = cpu.allocate(Xt.rows(), 1);
  k.diag(cpu, Xd, dd);
  const Eigen::MatrixXd Ks = cpu.download(Kd);
  const Eigen::MatrixXd expected_mean = Ks * W + Xt;  // difference outputs
  const Eigen::VectorXd expected_var = cpu.download(dd).col(0) - (Ks * Q * Ks.transpose()).diagonal();
  CHECK((mean - expected_mean).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((var - expected_var).cwiseAbs().maxCoeff() < 1e-9);
  CHECK_THROWS_WITH(p.predict_next("swim", X, Xt, mean, var), Catch::Contains("swim"));
}
