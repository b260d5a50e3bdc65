// Bad input to covariances: clear errors naming the covariance, the argument and the shape.
#include <catch2/catch.hpp>
#include <cmath>

#include "covariance/bias.h"
#include "covariance/linear.h"
#include "covariance/periodic.h"
#include "covariance/rbf.h"
#include "covariance/rbf_ard.h"
#include "covariance/composite.h"
#include "covariance/transition.h"
#include "covariance/white.h"
#include "support/backends.h"
#include "util/error.h"

using namespace tclvm::covariance;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;

TEST_CASE("zero, negative and non-finite hyperparameters are errors", "[covariance][errors]") {
  CHECK_THROWS_WITH(Rbf(2, 0.0, 1.0), Contains("rbf") && Contains("inverse_width") && Contains("positive"));
  CHECK_THROWS_WITH(Rbf(2, 1.0, -1.0), Contains("variance"));
  CHECK_THROWS_WITH(RbfArd(2, 1, 1, Eigen::Vector2d(1, 0)), Contains("input_scale[1]"));
  CHECK_THROWS_WITH(RbfArd(2, 1, 1, Eigen::Vector3d(1, 1, 1)), Contains("3 input scales"));
  CHECK_THROWS_WITH(White(2, 0), Contains("white"));
  CHECK_THROWS_WITH(Bias(2, NAN), Contains("bias"));
  CHECK_THROWS_WITH(Linear(2, -2), Contains("linear"));
  CHECK_THROWS_WITH(Periodic(Periodic::Embedding::Circle, -1), Contains("periodic"));
  CHECK_THROWS_WITH(TransitionSimilarity({{1, 2}}, 0), Contains("transition"));
  CHECK_THROWS_WITH(TransitionSimilarity({{1, 2}, {}}), Contains("set 1 is empty"));
  Rbf k(2);
  // exp(-1000) underflows to 0, exp(1000) overflows: neither is a positive finite value.
  CHECK_THROWS_WITH(k.set_params(Eigen::Vector2d(-1000, 0)), Contains("inverse_width"));
  CHECK_THROWS_WITH(k.set_params(Eigen::Vector2d(0, 1000)), Contains("variance"));
  CHECK_THROWS_WITH(k.set_params(Eigen::Vector3d(0, 0, 0)), Contains("got 3 parameters, expected 2"));
  CHECK(k.params() == Eigen::Vector2d(0, 0));  // unchanged by the rejected values
  auto s = make_sum({&k, &k});
  CHECK_THROWS(s->set_params(Eigen::Vector4d(0, 0, NAN, 0)));
  CHECK(s->params() == Eigen::Vector4d::Zero());
  const Rbf k3(3);
  CHECK_THROWS_WITH(make_sum({&k, &k3}), Contains("input dimension"));
}

TEST_CASE("NaN inputs and shape mismatches are errors naming the argument", "[covariance][errors]") {
  for (auto* b : tclvm::test::test_backends()) {
    INFO(b->name());
    const Rbf rbf(2);
    const Linear lin(2);
    auto X = b->upload(MatrixXd::Ones(4, 2)), Z = b->upload(MatrixXd::Ones(3, 2));
    MatrixXd bad = MatrixXd::Ones(4, 2);
    bad(3, 1) = NAN;
    auto Xn = b->upload(bad);
    auto K = b->allocate(4, 3);
    CHECK_THROWS_WITH(rbf.cross(*b, Xn, Z, K), Contains("rbf.cross") && Contains("X") && Contains("NaN"));
    CHECK_THROWS_WITH(lin.cross(*b, X, Xn, K), Contains("linear.cross") && Contains("Z"));
    auto wrong = b->allocate(4, 4);
    CHECK_THROWS_WITH(rbf.cross(*b, X, Z, wrong), Contains("K is 4x4, expected 4x3"));
    auto X3 = b->upload(MatrixXd::Ones(4, 3));
    CHECK_THROWS_WITH(rbf.square(*b, X3, wrong), Contains("expected 2 columns"));
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(3);
    auto G = b->allocate(4, 3);
    CHECK_THROWS_WITH(rbf.cross_gradient(*b, X, Z, G, nullptr, nullptr, dp), Contains("dparams has 3"));
    Eigen::VectorXd dp2 = Eigen::VectorXd::Zero(2);
    auto dZwrong = b->allocate(4, 2);
    CHECK_THROWS_WITH(rbf.cross_gradient(*b, X, Z, G, nullptr, &dZwrong, dp2), Contains("dZ is 4x2, expected 3x2"));
  }
}
