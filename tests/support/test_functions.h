#pragma once
// Test functions for the optimisers, in one place for the tests of both L-BFGS engines.
#include <Eigen/Dense>

namespace tclvm::test {

// Rosenbrock's function chained over n >= 2 coordinates (minimum 0 at all ones), gradient in g.
inline double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  g.setZero(x.size());
  double f = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i], b = 1 - x[i];
    f += 100 * a * a + b * b;
    g[i] += -400 * a * x[i] - 2 * b;
    g[i + 1] += 200 * a;
  }
  return f;
}

// The usual start (-1.2, 1, -1.2, 1, ...).
inline Eigen::VectorXd rosenbrock_start(Eigen::Index n) {
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x[i] = (i % 2 == 0) ? -1.2 : 1.0;
  return x;
}

}  // namespace tclvm::test
