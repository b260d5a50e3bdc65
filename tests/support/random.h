#pragma once
// Seeded random test inputs.
#include <Eigen/Dense>
#include <random>

namespace tclvm::test {

// r x c standard normal entries, reproducible for a seed.
inline Eigen::MatrixXd gaussian_matrix(Eigen::Index r, Eigen::Index c, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
  return m;
}

// r x c entries uniform in [-1, 1), drawn from g (the backend tests' inputs).
inline Eigen::MatrixXd uniform_matrix(std::mt19937& g, Eigen::Index r, Eigen::Index c) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = u(g);
  return m;
}

}  // namespace tclvm::test
