#pragma once
// One relative difference for the tests that compare two computations of the same matrix
// or number: max |a - b| over max |b| (a zero b counts through 1e-300, so any difference
// from an exact zero is large).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace tclvm::test {

inline double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), 1e-300);
}
inline double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace tclvm::test
