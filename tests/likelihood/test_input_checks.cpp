// Check once at the boundary: one FITC evaluation checks each input of each covariance call
// once, however many parts the covariance has (the composites call their parts' unchecked
// do_*). Counted through covariance::input_checks_run().
#include <catch2/catch.hpp>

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

TEST_CASE("one FITC evaluation checks its inputs once per call, not once per kernel part",
          "[likelihood][fitc][covariance][errors]") {
  auto& b = unfused_cpu_backend();
  // Kuu (Z), Kuf (Z, X), diag Kff (X), and the three gradients with the same inputs.
  const std::uint64_t per_evaluation = 1 + 2 + 1 + 2 + 1 + 1;
  // The fused row passes compute K_uf and its contraction themselves: K_uu, diag K_ff and
  // their gradients remain.
  CHECK(checks_of_one_evaluation(cpu_backend(), *covariance::make_covariance("rbf", 2)) == 1 + 1 + 1 + 1);
  CHECK(checks_of_one_evaluation(b, *covariance::make_covariance("rbf", 2)) == per_evaluation);
  // Before the checks moved to the public entry points, this kernel made 3 x 8 = 24.
  CHECK(checks_of_one_evaluation(b, *covariance::make_covariance("sum(rbf,bias,white)", 2)) == per_evaluation);
  CHECK(checks_of_one_evaluation(b, *covariance::make_covariance("sum(product(rbf,linear),rbfard,white)", 2)) ==
        per_evaluation);
}
