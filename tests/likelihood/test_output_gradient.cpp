// dL/dY and replaced outputs: what the GPDM prior (whose outputs are latent points) needs.
#include <catch2/catch.hpp>

#include "support/random.h"

#include <random>

#include "likelihood/fitc_likelihood.h"
#include "likelihood/full_gp_likelihood.h"
#include "likelihood_helpers.h"
#include "support/backends.h"
#include "util/error.h"

using namespace tclvm;

namespace {
Eigen::MatrixXd random_matrix(Eigen::Index r, Eigen::Index c, unsigned seed) {
  return tclvm::test::gaussian_matrix(r, c, seed);
}
template <class Lik>
void check_output_gradient(compute::Backend& b, bool fitc) {
  const Eigen::Index N = 15, D = 3, q = 2, M = 6;
  const Eigen::MatrixXd X = random_matrix(N, q, 1), Z = random_matrix(M, q, 2), Y0 = random_matrix(N, D, 3);
  auto k = test::rbf_bias_white(q, 0.8, 1.0, 0.1, 0.05);
  Lik lik(b, Y0);
  const auto Xd = b.upload(X), Zd = b.upload(Z);
  auto f = [&](const Eigen::VectorXd& y, Eigen::VectorXd* g) {
    lik.set_Y(y.reshaped(N, D));
    if (!g) return lik.evaluate(Xd, fitc ? &Zd : nullptr, *k, std::log(20.0), nullptr);
    auto dX = b.allocate(N, q), dZ = b.allocate(M, q);
    b.fill(0, dX);
    b.fill(0, dZ);
    Eigen::MatrixXd dY;
    likelihood::LikelihoodGradient lg;
    lg.dX = &dX;
    lg.dZ = fitc ? &dZ : nullptr;
    lg.dY = &dY;
    const double v = lik.evaluate(Xd, fitc ? &Zd : nullptr, *k, std::log(20.0), &lg);
    *g = dY.reshaped();
    return v;
  };
  const auto r = check_gradient(f, Y0.reshaped());
  INFO(b.name() << (fitc ? " fitc: " : " full: ") << r.report());
  CHECK(r.ok);
  // Replacing the outputs gives exactly what a likelihood built on them gives.
  const Eigen::MatrixXd Y1 = random_matrix(N, D, 4);
  lik.set_Y(Y1);
  Lik fresh(b, Y1);
  CHECK(lik.evaluate(Xd, fitc ? &Zd : nullptr, *k, 1.0, nullptr) ==
        fresh.evaluate(Xd, fitc ? &Zd : nullptr, *k, 1.0, nullptr));
  CHECK_THROWS_WITH(lik.set_Y(Eigen::MatrixXd::Zero(N, D + 1)), Catch::Contains("expected 15x3"));
}
}  // namespace

TEST_CASE("likelihood gradients with respect to the outputs", "[likelihood][outputs][gradient]") {
  for (compute::Backend* b : test::test_backends()) {
    check_output_gradient<likelihood::FitcLikelihood>(*b, true);
    check_output_gradient<likelihood::FullGpLikelihood>(*b, false);
  }
}
