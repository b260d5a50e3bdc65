// The stationary-profile primitive (Backend::stationary_cross / stationary_contract):
// values against closed forms written out here and the squared exponential bit for bit as
// sqexp_* (OpenCL against the CPU: test_agreement.cpp).
#include <catch2/catch.hpp>
#include <cmath>

#include "support/backends.h"

using namespace tclvm::compute;
using tclvm::test::cpu_backend;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST_CASE("stationary profiles give their closed forms", "[compute][profile]") {
  Backend& b = cpu_backend();
  // One pair at distance d = 0.8 with inverse width w = 1 / l^2, l = 0.5: s = d / l.
  const MatrixXd X = MatrixXd::Constant(1, 1, 0.3), Z = MatrixXd::Constant(1, 1, -0.5);
  const double l = 0.5, s = 0.8 / l, var = 1.7, a = 0.7;
  const VectorXd w = VectorXd::Constant(1, 1 / (l * l));
  auto K = b.allocate(1, 1);
  const auto at = [&](const Profile& p) {
    b.stationary_cross(p, b.upload(X), b.upload(Z), w, var, K);
    return b.download(K)(0, 0);
  };
  CHECK(at({Profile::Kind::Matern32}) == Approx(var * (1 + std::sqrt(3.0) * s) * std::exp(-std::sqrt(3.0) * s)).epsilon(1e-14));
  CHECK(at({Profile::Kind::Matern52}) ==
        Approx(var * (1 + std::sqrt(5.0) * s + 5 * s * s / 3) * std::exp(-std::sqrt(5.0) * s)).epsilon(1e-14));
  CHECK(at({Profile::Kind::RationalQuadratic, a}) == Approx(var * std::pow(1 + s * s / (2 * a), -a)).epsilon(1e-14));
  // The rational quadratic tends to the squared exponential as alpha grows.
  CHECK(at({Profile::Kind::RationalQuadratic, 1e6}) == Approx(at({})).epsilon(1e-5));  // O(r2^2 / alpha) apart
  CHECK(at({}) == Approx(var * std::exp(-0.5 * s * s)).epsilon(1e-14));
  // At r = 0 every profile is the variance.
  b.stationary_cross({Profile::Kind::Matern52}, b.upload(X), b.upload(X), w, var, K);
  CHECK(b.download(K)(0, 0) == var);
  CHECK_THROWS_WITH(at({Profile::Kind::RationalQuadratic, 0.0}), Contains("alpha must be positive"));
  CHECK_THROWS_WITH(at({Profile::Kind::RationalQuadratic, NAN}), Contains("alpha must be positive"));
}

TEST_CASE("the squared-exponential profile is sqexp_cross and sqexp_contract bit for bit", "[compute][profile]") {
  Backend& b = cpu_backend();
  const MatrixXd X = MatrixXd::Random(9, 3), Z = MatrixXd::Random(4, 3), G = MatrixXd::Random(9, 4);
  const VectorXd w = VectorXd::Constant(3, 1.3);
  auto K1 = b.allocate(9, 4), K2 = b.allocate(9, 4);
  b.sqexp_cross(b.upload(X), b.upload(Z), w, 0.8, K1);
  b.stationary_cross({}, b.upload(X), b.upload(Z), w, 0.8, K2);
  CHECK(b.download(K1) == b.download(K2));
  auto dX1 = b.upload(MatrixXd::Zero(9, 3)), dX2 = b.upload(MatrixXd::Zero(9, 3));
  VectorXd dw1 = VectorXd::Zero(3), dw2 = VectorXd::Zero(3);
  double v1 = 0, v2 = 0, a2 = 0;
  b.sqexp_contract(b.upload(X), b.upload(Z), w, 0.8, b.upload(G), &dX1, nullptr, &dw1, &v1);
  b.stationary_contract({}, b.upload(X), b.upload(Z), w, 0.8, b.upload(G), &dX2, nullptr, &dw2, &v2, &a2);
  CHECK(b.download(dX1) == b.download(dX2));
  CHECK(dw1 == dw2);
  CHECK(v1 == v2);
  CHECK(a2 == 0);
}
