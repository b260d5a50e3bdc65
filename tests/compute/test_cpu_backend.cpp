// CpuBackend against naive loop references, so the reference itself is checked.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "compute/cpu/cpu_backend.h"
#include "support/compare.h"
#include "support/random.h"

using namespace tclvm::compute;
using Eigen::MatrixXd;
using tclvm::test::rel;
using tclvm::test::uniform_matrix;

TEST_CASE("CpuBackend sqexp_cross and sqexp_contract match naive loops", "[compute][cpu]") {
  CpuBackend b;
  std::mt19937 g(3);
  const Index n = 7, m = 5, q = 3;
  const MatrixXd X = uniform_matrix(g, n, q), Z = uniform_matrix(g, m, q), G = uniform_matrix(g, n, m);
  const Eigen::VectorXd w = Eigen::Vector3d(0.7, 1.9, 0.3);
  const double var = 1.6;
  MatrixXd K(n, m), dX = MatrixXd::Zero(n, q), dZ = MatrixXd::Zero(m, q);
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(q);
  double dv = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < m; ++j) {
      double r2 = 0;
      for (Index d = 0; d < q; ++d) r2 += w[d] * std::pow(X(i, d) - Z(j, d), 2);
      K(i, j) = var * std::exp(-0.5 * r2);
      const double t = G(i, j) * K(i, j);
      dv += t / var;
      for (Index d = 0; d < q; ++d) {
        dX(i, d) -= t * w[d] * (X(i, d) - Z(j, d));
        dZ(j, d) += t * w[d] * (X(i, d) - Z(j, d));
        dw[d] -= 0.5 * t * std::pow(X(i, d) - Z(j, d), 2);
      }
    }
  auto Xd = b.upload(X), Zd = b.upload(Z), Gd = b.upload(G);
  auto Kd = b.allocate(n, m);
  b.sqexp_cross(Xd, Zd, w, var, Kd);
  CHECK(rel(b.download(Kd), K) < 1e-14);
  auto dXd = b.upload(MatrixXd::Ones(n, q)), dZd = b.upload(MatrixXd::Ones(m, q));
  Eigen::VectorXd dwd = Eigen::VectorXd::Ones(q);
  double dvd = 1;
  b.sqexp_contract(Xd, Zd, w, var, Gd, &dXd, &dZd, &dwd, &dvd);  // accumulates onto ones
  CHECK(rel(b.download(dXd), dX.array() + 1) < 1e-14);
  CHECK(rel(b.download(dZd), dZ.array() + 1) < 1e-14);
  CHECK(rel(dwd, dw.array() + 1) < 1e-14);
  CHECK(dvd == Approx(dv + 1).epsilon(1e-14));

  // Square block with dX aliasing dZ: both argument terms land in the same matrix.
  auto Gs = b.upload(uniform_matrix(g, n, n));
  auto both = b.upload(MatrixXd::Zero(n, q)), first = b.upload(MatrixXd::Zero(n, q)),
       second = b.upload(MatrixXd::Zero(n, q));
  b.sqexp_contract(Xd, Xd, w, var, Gs, &both, &both, nullptr, nullptr);
  b.sqexp_contract(Xd, Xd, w, var, Gs, &first, &second, nullptr, nullptr);
  CHECK(rel(b.download(both), b.download(first) + b.download(second)) < 1e-14);
}

TEST_CASE("CpuBackend dense and element-wise operations match their definitions", "[compute][cpu]") {
  CpuBackend b;
  std::mt19937 g(4);
  const MatrixXd A = uniform_matrix(g, 6, 4), B = uniform_matrix(g, 4, 3), C = uniform_matrix(g, 6, 3);
  auto Ad = b.upload(A), Bd = b.upload(B), Cd = b.upload(C);
  b.gemm(Transpose::No, Transpose::No, 2.0, Ad, Bd, 0.5, Cd);
  CHECK(rel(b.download(Cd), 2.0 * A * B + 0.5 * C) < 1e-14);
  auto S = b.upload(MatrixXd::Constant(4, 4, NAN));  // beta = 0 ignores the contents
  b.syrk(Transpose::Yes, 1.5, Ad, 0, S);
  CHECK(rel(b.download(S), 1.5 * A.transpose() * A) < 1e-14);
  MatrixXd L = uniform_matrix(g, 4, 4).triangularView<Eigen::Lower>();
  L.diagonal().array() += 3;
  auto Ld = b.upload(L), Bt = b.upload(B);
  b.trsm_lower(Transpose::Yes, Ld, Bt);
  CHECK(rel(L.transpose() * b.download(Bt), B) < 1e-13);
  CHECK(b.trace(b.upload(L)) == Approx(L.trace()));
  CHECK(b.all_finite(Ad));
  MatrixXd bad = A;
  bad(2, 1) = NAN;
  CHECK_FALSE(b.all_finite(b.upload(bad)));
  bad(2, 1) = INFINITY;
  CHECK_FALSE(b.all_finite(b.upload(bad)));
}
