#pragma once
// Per-column normalisation of the protocol: bias = column mean, scale = 1 / column
// standard deviation (N - 1 denominator); normalised = (y - bias) .* scale.
//
// A column whose training values are all equal has standard deviation 0: it gets
// scale 1 (normalised values are then y - bias, 0 on the training set) instead of an
// infinite scale, and is listed in constant_columns so callers can report it.
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

namespace tclvm::data {

// The reductions Normalisation::fit_parts needs when the rows are split across processes
// (lib/parallel: one MPI rank per part): each sums, or takes the maximum of, data[0, n)
// over every part, in place. Every part calls them at the same points with the same n.
class ColumnReduction {
 public:
  virtual ~ColumnReduction() = default;
  virtual void sum(double* data, std::size_t n) = 0;
  virtual void max(double* data, std::size_t n) = 0;
};

struct Normalisation {
  Eigen::RowVectorXd bias;
  Eigen::RowVectorXd scale;
  std::vector<int> constant_columns;

  // Statistics of Y's columns; tclvm::Error for fewer than 2 rows (no N-1 std), and naming
  // the column (and row) for a non-finite value or a mean / standard deviation that is not
  // finite (values so large, e.g. 1e200, that their square overflows).
  static Normalisation fit(const Eigen::MatrixXd& Y);
  // fit() of the rows of every part stacked in part order, each part holding only its own
  // rows Y_part, the first of them row first_row of the whole (for the messages). The same
  // two passes: count, column sums and extremes, then the squared deviations from the
  // summed mean, so the result equals fit()'s to the rounding of the sums (exactly, for
  // one part). Every part gets the same result, or throws the same Error fit() would,
  // naming the column and the row of the whole.
  static Normalisation fit_parts(const Eigen::MatrixXd& Y_part, Eigen::Index first_row, ColumnReduction& reduce);

  int dim() const { return static_cast<int>(bias.size()); }
  // (Y - bias) .* scale, row by row; tclvm::Error naming the shapes when they differ.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& Y) const;
  // The inverse: Z ./ scale + bias.
  Eigen::MatrixXd undo(const Eigen::MatrixXd& Z) const;
};

}  // namespace tclvm::data
