// Check once at the boundary: one FITC evaluation checks X and Z once each for NaN/inf,
// however many covariance calls and kernel parts it makes (FitcLikelihood::evaluate opens a
// covariance::CheckedInputs; the composites call their parts' unchecked do_*). Counted
// through covariance::input_checks_run().
#include <catch2/catch.hpp>

#include <cmath>

#include "covariance/checks.h"
#include "covariance/registry.h"
#include "likelihood/fitc_likelihood.h"
#include "likelihood_helpers.h"
#include "support/backends.h"

using namespace tclvm;
using namespace tclvm::test;

namespace {
// The input checks one FITC evaluation with gradients makes with kernel k.
std::uint64_t checks_of_one_evaluation(compute::Backend& b, const covariance::Covariance& k) {
  Eigen::MatrixXd X, Y;
  make_data(30, 2, 3, 5, X, Y);
  likelihood::FitcLikelihood lik(b, Y);
  const auto Xd = b.upload(X), Zd = b.upload(Eigen::MatrixXd(X.topRows(6)));
  auto dX = b.allocate(30, 2), dZ = b.allocate(6, 2);
  b.fill(0, dX);
  b.fill(0, dZ);
  likelihood::LikelihoodGradient g;
  g.dX = &dX;
  g.dZ = &dZ;
  const std::uint64_t before = covariance::input_checks_run();
  lik.evaluate(Xd, &Zd, k, std::log(10.0), &g);
  return covariance::input_checks_run() - before;
}
}  // namespace

TEST_CASE("one FITC evaluation checks X and Z once each, not once per covariance call or part",
          "[likelihood][fitc][covariance][errors]") {
  // Every covariance call of an evaluation (K_uu, K_uf, diag K_ff and their gradients) takes
  // the same X and Z, which FitcLikelihood::evaluate checks once each (covariance::CheckedInputs:
  // each check is a device round trip). Before, each call checked its own: 1 + 2 + 1 + 2 + 1 + 1
  // = 8 on the unfused stages, 4 on the fused passes; before that, this kernel's parts made 24.
  for (compute::Backend* b : {&unfused_cpu_backend(), &cpu_backend()}) {
    CHECK(checks_of_one_evaluation(*b, *covariance::make_covariance("rbf", 2)) == 2);
    CHECK(checks_of_one_evaluation(*b, *covariance::make_covariance("sum(rbf,bias,white)", 2)) == 2);
    CHECK(checks_of_one_evaluation(*b, *covariance::make_covariance("sum(product(rbf,linear),rbfard,white)", 2)) == 2);
  }
}

TEST_CASE("a FITC evaluation still refuses NaN in X or Z by name, and checks again afterwards",
          "[likelihood][fitc][covariance][errors]") {
  // On every backend: OpenCL checks X and Z in one round trip (Backend::all_finite_each), and
  // still names the first bad one of the list (X before Z).
  for (compute::Backend* bp : test_backends()) {
    compute::Backend& b = *bp;
    INFO("backend " << b.name());
    Eigen::MatrixXd X, Y;
    make_data(30, 2, 3, 5, X, Y);
    likelihood::FitcLikelihood lik(b, Y);
    const auto k = covariance::make_covariance("sum(rbf,bias,white)", 2);
    Eigen::MatrixXd Xn = X;
    Xn(7, 1) = std::nan("");
    const auto Xd = b.upload(X), Xnd = b.upload(Xn), Zd = b.upload(Eigen::MatrixXd(X.topRows(6))),
               Znd = b.upload(Eigen::MatrixXd(Xn.topRows(8)));
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(lik.evaluate(Xnd, &Zd, *k, std::log(10.0), nullptr),
                      Contains("FitcLikelihood::evaluate") && Contains("argument X") && Contains("NaN"));
    CHECK_THROWS_WITH(lik.evaluate(Xd, &Znd, *k, std::log(10.0), nullptr), Contains("argument Z") && Contains("NaN"));
    CHECK_THROWS_WITH(lik.evaluate(Xnd, &Znd, *k, std::log(10.0), nullptr), Contains("argument X (30x2)"));
    // The refused evaluations left nothing trusted: a covariance call of its own checks again.
    compute::DeviceMatrix K = b.allocate(30, 30);
    CHECK_THROWS_WITH(k->square(b, Xnd, K), Contains("square") && Contains("NaN"));
    const double value = lik.evaluate(Xd, &Zd, *k, std::log(10.0), nullptr);
    CHECK(std::isfinite(value));
    CHECK_THROWS_WITH(k->square(b, Xnd, K), Contains("square") && Contains("NaN"));
  }
}

TEST_CASE("all_finite_each answers each matrix as all_finite does, on every backend", "[compute][errors]") {
  for (compute::Backend* bp : test_backends()) {
    compute::Backend& b = *bp;
    INFO("backend " << b.name());
    Eigen::MatrixXd good = Eigen::MatrixXd::Random(300, 7), nan = good, inf = good;
    nan(299, 6) = std::nan("");  // the last entry: the last work-group's share
    inf(0, 0) = -INFINITY;
    const auto g = b.upload(good), n = b.upload(nan), i = b.upload(inf), e = b.allocate(0, 3);
    CHECK(b.all_finite_each({&g, &n, &g, &i, &e}) == std::vector<bool>{true, false, true, false, true});
    CHECK(b.all_finite_each({}).empty());
    CHECK(b.all_finite_each({&n}) == std::vector<bool>{false});
  }
}

TEST_CASE("all_finite_each_later answers as all_finite_each, after other work or never", "[compute][errors]") {
  for (compute::Backend* bp : test_backends()) {
    compute::Backend& b = *bp;
    INFO("backend " << b.name());
    Eigen::MatrixXd good = Eigen::MatrixXd::Random(500, 3), bad = good;
    bad(123, 2) = std::nan("");
    const auto g = b.upload(good), n = b.upload(bad);
    auto check = b.all_finite_each_later({&g, &n, &g});
    // Work queued after the check, and a wait, before the answer (the answer arrives with it).
    compute::DeviceMatrix K = b.allocate(500, 500);
    covariance::make_covariance("rbf", 3)->square(b, g, K);
    Eigen::MatrixXd host;
    b.download(K, host);
    CHECK(check->answer() == std::vector<bool>{true, false, true});
    // A check dropped unanswered waits for its read before freeing its memory.
    for (int i = 0; i < 20; ++i) b.all_finite_each_later({&n, &g});
    CHECK(b.all_finite_each({&g, &n}) == std::vector<bool>{true, false});
  }
}
