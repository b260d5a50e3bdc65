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

}  // namespace tclvm::test
