#pragma once
// Finite-difference checks of a covariance's cross/square/diag gradients with respect to
// X, Z and the parameters at once: f(X, Z, params) = sum(G .* K) for fixed random G.
#include <catch2/catch.hpp>
#include <random>

#include "covariance/covariance.h"
#include "util/gradient_check.h"

namespace tclvm::test {

using covariance::Covariance;
using compute::Backend;
using compute::DeviceMatrix;

inline Eigen::MatrixXd random_matrix(std::mt19937& rng, Eigen::Index r, Eigen::Index c,
                                     double lo = -1, double hi = 1) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = u(rng);
  return m;
}

enum class Block { Cross, Square, Diag };

inline const char* block_name(Block b) {
  return b == Block::Cross ? "cross" : b == Block::Square ? "square" : "diag";
}

// theta = [vec(X), vec(Z) (cross only), params]
inline GradientCheckResult check_covariance_gradient(Backend& b, const Covariance& cov0,
                                                     Block block, const Eigen::MatrixXd& X0,
                                                     const Eigen::MatrixXd& Z0,
                                                     const Eigen::MatrixXd& G0,
                                                     double tolerance = 1e-6) {
  const Eigen::Index n = X0.rows(), q = X0.cols(), m = Z0.rows(), P = cov0.num_params();
  const Eigen::Index nz = block == Block::Cross ? m * q : 0;
  Eigen::VectorXd theta(n * q + nz + P);
  theta.head(n * q) = X0.reshaped();
  if (nz) theta.segment(n * q, nz) = Z0.reshaped();
  theta.tail(P) = cov0.params();
  auto cov = cov0.clone();
  const DeviceMatrix G = b.upload(G0);
  Objective f = [&](const Eigen::VectorXd& t, Eigen::VectorXd* grad) {
    cov->set_params(t.tail(P));
    const Eigen::MatrixXd Xh = t.head(n * q).reshaped(n, q);
    const DeviceMatrix X = b.upload(Xh);
    DeviceMatrix Z;
    if (nz) Z = b.upload(Eigen::MatrixXd(t.segment(n * q, nz).reshaped(m, q)));
    DeviceMatrix K = block == Block::Cross    ? b.allocate(n, m)
                     : block == Block::Square ? b.allocate(n, n)
                                              : b.allocate(n, 1);
    if (block == Block::Cross) cov->cross(b, X, Z, K);
    else if (block == Block::Square) cov->square(b, X, K);
    else cov->diag(b, X, K);
    const double value = b.dot(G, K);
    if (grad) {
      DeviceMatrix dX = b.allocate(n, q);
      b.fill(0, dX);
      DeviceMatrix dZ;
      if (nz) {
        dZ = b.allocate(m, q);
        b.fill(0, dZ);
      }
      Eigen::VectorXd dp = Eigen::VectorXd::Zero(P);
      if (block == Block::Cross) cov->cross_gradient(b, X, Z, G, &dX, &dZ, dp);
      else if (block == Block::Square) cov->square_gradient(b, X, G, &dX, dp);
      else cov->diag_gradient(b, X, G, &dX, dp);
      grad->resize(t.size());
      grad->head(n * q) = b.download(dX).reshaped();
      if (nz) grad->segment(n * q, nz) = b.download(dZ).reshaped();
      grad->tail(P) = dp;
    }
    return value;
  };
  GradientCheckOptions opt;
  opt.relative_tolerance = tolerance;
  opt.absolute_tolerance = tolerance * 1e-2;
  for (Eigen::Index i = 0; i < n * q; ++i) opt.names.push_back("X[" + std::to_string(i) + "]");
  for (Eigen::Index i = 0; i < nz; ++i) opt.names.push_back("Z[" + std::to_string(i) + "]");
  for (auto& s : cov0.param_names()) opt.names.push_back(s);
  return check_gradient(f, theta, opt);
}

// All three blocks on random inputs of the given sizes.
inline void check_all_gradients(Backend& b, const Covariance& cov, Eigen::Index n, Eigen::Index m,
                                unsigned seed, double tolerance = 1e-6,
                                double input_lo = -1, double input_hi = 1) {
  std::mt19937 rng(seed);
  const Eigen::Index q = cov.input_dim();
  const Eigen::MatrixXd X = random_matrix(rng, n, q, input_lo, input_hi);
  const Eigen::MatrixXd Z = random_matrix(rng, m, q, input_lo, input_hi);
  for (Block block : {Block::Cross, Block::Square, Block::Diag}) {
    const Eigen::MatrixXd G = block == Block::Cross    ? random_matrix(rng, n, m)
                              : block == Block::Square ? random_matrix(rng, n, n)
                                                       : random_matrix(rng, n, 1);
    auto r = check_covariance_gradient(b, cov, block, X, Z, G, tolerance);
    INFO(b.name() << " " << cov.name() << " " << block_name(block) << "\n" << r.report(8));
    CHECK(r.ok);
  }
}

}  // namespace tclvm::test
