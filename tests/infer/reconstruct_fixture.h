#pragma once
// A GP whose posterior is computed here by hand, for the reconstruction tests: latent
// points on a circle, poses a smooth function of them, the exact posterior on them.
#include <cmath>

#include "compute/cpu/cpu_backend.h"
#include "covariance/covariance.h"
#include "covariance/rbf.h"
#include "infer/predictive.h"

namespace tclvm::test {

using Eigen::Index;

// n points on the unit circle, the first at angle 2 pi offset / n; direction -1 runs clockwise.
inline Eigen::MatrixXd circle(Index n, double offset, double direction = 1) {
  Eigen::MatrixXd X(n, 2);
  for (Index i = 0; i < n; ++i) {
    const double a = direction * 2 * M_PI * (i + offset) / n;
    X.row(i) << std::cos(a), std::sin(a);
  }
  return X;
}

inline Eigen::MatrixXd poses(const Eigen::MatrixXd& X) {
  Eigen::MatrixXd Y(X.rows(), 6);
  for (Index i = 0; i < X.rows(); ++i) {
    const double a = X(i, 0), b = X(i, 1);
    Y.row(i) << a, b, a * b, a * a - b * b, std::sin(2 * a), 0.5 * a + b;
  }
  return Y;
}

// The exact GP posterior on (X, Y): W = (K + s I)^-1 Y, Q = (K + s I)^-1.
inline infer::PredictiveState exact_state(const covariance::Covariance& k, const Eigen::MatrixXd& X,
                                          const Eigen::MatrixXd& Y, double noise) {
  compute::CpuBackend cpu;
  auto Xd = cpu.upload(X);
  auto K = cpu.allocate(X.rows(), X.rows());
  k.cross(cpu, Xd, Xd, K);
  Eigen::MatrixXd C = cpu.download(K);
  C.diagonal().array() += noise;
  const Eigen::MatrixXd Ci = C.inverse();
  return {X, Ci * Y, Ci};
}

// The difference dynamics x[t] -> x[t+1] - x[t] of a closed trajectory X.
inline infer::PredictiveState difference_dynamics(const covariance::Covariance& k, const Eigen::MatrixXd& X,
                                                  double noise) {
  const Eigen::MatrixXd Xin = X.topRows(X.rows() - 1);
  return exact_state(k, Xin, X.bottomRows(X.rows() - 1) - Xin, noise);
}

// A trained-looking model: 40 training points on the circle, the exact mapping to poses() and
// the dynamics of going round the circle forwards.
struct CircleModel {
  covariance::Rbf k{2, 2.0, 1.0};
  Eigen::MatrixXd Xtr = circle(40, 0), Ytr = poses(Xtr);
  infer::Predictive mapping{k, exact_state(k, Xtr, Ytr, 1e-4)};
  infer::Predictive forward{k, difference_dynamics(k, Xtr, 1e-4)};
};

// A function of latent points for check_gradient: x is the n x q points column-major, and
// the value is the sum of the terms, each called as term(X, dX) with dX null when no
// gradient is asked and otherwise the n x q gradient it adds to (the mapping's likelihood,
// the dynamics'), in the order given.
template <class... Terms>
auto latent_objective(Index n, Index q, Terms... terms) {
  return [=](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const Eigen::MatrixXd X = x.reshaped(n, q);
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(n, q);
    double v = 0;
    ((v += terms(X, g ? &dX : nullptr)), ...);
    if (g) *g = dX.reshaped();
    return v;
  };
}

}  // namespace tclvm::test
