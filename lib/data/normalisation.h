#pragma once
// Per-column normalisation of the protocol: bias = column mean, scale = 1 / column
// standard deviation (N - 1 denominator); normalised = (y - bias) .* scale.
//
// A column whose training values are all equal has standard deviation 0: it gets
// scale 1 (normalised values are then y - bias, 0 on the training set) instead of an
// infinite scale, and is listed in constant_columns so callers can report it.
#include <Eigen/Dense>
#include <vector>

namespace tclvm::data {

struct Normalisation {
  Eigen::RowVectorXd bias;
  Eigen::RowVectorXd scale;
  std::vector<int> constant_columns;

  // Statistics of Y's columns; tclvm::Error for fewer than 2 rows (no N-1 std), and naming
  // the column (and row) for a non-finite value or a mean / standard deviation that is not
  // finite (values so large, e.g. 1e200, that their square overflows).
  static Normalisation fit(const Eigen::MatrixXd& Y);

  int dim() const { return static_cast<int>(bias.size()); }
  // (Y - bias) .* scale, row by row; tclvm::Error naming the shapes when they differ.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& Y) const;
  // The inverse: Z ./ scale + bias.
  Eigen::MatrixXd undo(const Eigen::MatrixXd& Z) const;
};

}  // namespace tclvm::data
