// Matérn 3/2, 5/2 and the rational quadratic (IsotropicStationary on the backend's
// profiles), reached through the registry: gradients against finite differences on every
// backend, alone and composed, and their parameter checks.
#include <catch2/catch.hpp>

#include "covariance/isotropic.h"
#include "covariance/registry.h"
#include "harness.h"
#include "support/backends.h"

using namespace tclvm::covariance;
using Catch::Matchers::Contains;
using tclvm::test::check_all_gradients;
using tclvm::test::test_backends;

namespace {
std::unique_ptr<Covariance> at(const std::string& spec, Index q, std::initializer_list<double> log_params) {
  auto k = make_covariance(spec, q);
  Eigen::VectorXd p(static_cast<Index>(log_params.size()));
  Index i = 0;
  for (double v : log_params) p[i++] = v;
  k->set_params(p);
  return k;
}
}  // namespace

TEST_CASE("Matern and rational quadratic gradients match finite differences", "[covariance][gradient][profile]") {
  const auto m32 = at("matern32", 3, {0.4, -0.2});
  const auto m52 = at("matern52", 3, {-0.3, 0.25});
  const auto rq = at("ratquad", 3, {0.2, 0.1, -0.4});
  const auto composed = at("sum(product(matern52,linear),ratquad,white)", 2, {0.1, 0.2, -0.3, 0.3, -0.1, 0.5, -2});
  CHECK(rq->param_names() == std::vector<std::string>{"ratquad.inverse_width", "ratquad.variance", "ratquad.alpha"});
  for (auto* b : test_backends()) {
    for (const Covariance* c : {m32.get(), m52.get(), rq.get()}) {
      check_all_gradients(*b, *c, 6, 4, 41);
      check_all_gradients(*b, *c, 1, 3, 42);  // n = 1
    }
    check_all_gradients(*b, *composed, 5, 7, 43);
  }
}

TEST_CASE("Matern and rational quadratic reject bad hyperparameters", "[covariance][errors][profile]") {
  using tclvm::compute::Profile;
  CHECK_THROWS_WITH(IsotropicStationary("ratquad", 2, {Profile::Kind::RationalQuadratic, -1.0}),
                    Contains("ratquad") && Contains("alpha") && Contains("positive"));
  CHECK_THROWS_WITH(IsotropicStationary("matern52", 2, {Profile::Kind::Matern52}, 0.0), Contains("inverse_width"));
  auto rq = make_covariance("ratquad", 1);
  CHECK_THROWS_WITH(rq->set_params(Eigen::Vector3d(0, 0, 800)), Contains("alpha"));
  CHECK_THROWS_WITH(rq->set_params(Eigen::Vector2d(0, 0)), Contains("expected 3"));
}
