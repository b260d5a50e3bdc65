// The stationary-profile primitive (Backend::stationary_cross / stationary_contract):
// values against closed forms written out here, the squared exponential bit for bit as
// sqexp_*, and OpenCL against the CPU at awkward sizes (n = 1, sizes off the work-group
// size, q from 1 to 9) for every profile.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "support/backends.h"

using namespace tclvm::compute;
using tclvm::test::cpu_backend;
using tclvm::test::opencl_backend;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
MatrixXd rnd(std::mt19937& g, Index r, Index c) {
  std::uniform_real_distribution<double> u(-1, 1);
  MatrixXd m(r, c);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = u(g);
  return m;
}
double rel(const MatrixXd& a, const MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  const double scale = b.cwiseAbs().maxCoeff();
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return scale == 0 ? diff : diff / scale;
}
const Profile kProfiles[] = {{Profile::Kind::Matern32}, {Profile::Kind::Matern52},
                             {Profile::Kind::RationalQuadratic, 0.7}};
const char* label(const Profile& p) {
  return p.kind == Profile::Kind::Matern32 ? "matern32" : p.kind == Profile::Kind::Matern52 ? "matern52" : "ratquad";
}
}  // namespace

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
  std::mt19937 g(3);
  const MatrixXd X = rnd(g, 9, 3), Z = rnd(g, 4, 3), G = rnd(g, 9, 4);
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

TEST_CASE("OpenCL matches CPU: stationary profiles at awkward sizes", "[compute][opencl][profile]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(cl_or_skip);
  Backend& cpu = cpu_backend();
  Backend& cl = *opencl_backend();
  std::mt19937 g(7);
  struct Size {
    Index n, m, q;
  };
  for (const Size s : {Size{1, 1, 1}, Size{7, 5, 3}, Size{13, 17, 2}, Size{70, 9, 5}, Size{33, 3, 9}}) {
    const MatrixXd X = rnd(g, s.n, s.q), Z = rnd(g, s.m, s.q), G = rnd(g, s.n, s.m), Gs = rnd(g, s.n, s.n);
    VectorXd w = (rnd(g, s.q, 1).array() + 1.5).matrix();
    for (const Profile& p : kProfiles) {
      INFO(label(p) << " n " << s.n << " m " << s.m << " q " << s.q);
      MatrixXd K[2], dX[2], dZ[2], dS[2];
      VectorXd dw[2];
      double dv[2] = {0, 0}, da[2] = {0, 0};
      Backend* bs[2] = {&cpu, &cl};
      for (int i = 0; i < 2; ++i) {
        Backend& b = *bs[i];
        const auto Xd = b.upload(X), Zd = b.upload(Z);
        auto Kd = b.allocate(s.n, s.m);
        b.stationary_cross(p, Xd, Zd, w, 1.3, Kd);
        K[i] = b.download(Kd);
        auto dXd = b.upload(MatrixXd::Ones(s.n, s.q)), dZd = b.upload(MatrixXd::Ones(s.m, s.q));
        dw[i] = VectorXd::Zero(s.q);
        b.stationary_contract(p, Xd, Zd, w, 1.3, b.upload(G), &dXd, &dZd, &dw[i], &dv[i], &da[i]);
        dX[i] = b.download(dXd);
        dZ[i] = b.download(dZd);
        // The square block: X is both arguments, one gradient matrix.
        auto both = b.upload(MatrixXd::Zero(s.n, s.q));
        b.stationary_contract(p, Xd, Xd, w, 1.3, b.upload(Gs), &both, &both, nullptr, nullptr, nullptr);
        dS[i] = b.download(both);
      }
      CHECK(rel(K[1], K[0]) < 1e-12);
      CHECK(rel(dX[1], dX[0]) < 1e-10);
      CHECK(rel(dZ[1], dZ[0]) < 1e-10);
      CHECK(rel(dS[1], dS[0]) < 1e-10);
      CHECK(rel(dw[1], dw[0]) < 1e-10);
      CHECK(dv[1] == Approx(dv[0]).epsilon(1e-10));
      CHECK(da[1] == Approx(da[0]).epsilon(1e-10).margin(1e-12));
    }
  }
}
