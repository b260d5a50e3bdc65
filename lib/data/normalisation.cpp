#include "data/normalisation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "util/error.h"

namespace tclvm::data {

namespace {
void check_cols(const Normalisation& n, const Eigen::MatrixXd& Y, const char* what) {
  if (Y.cols() != n.dim())
    throw Error(std::string("Normalisation::") + what + ": a " + std::to_string(Y.rows()) + " x " + std::to_string(Y.cols()) +
                " matrix against statistics of " + std::to_string(n.dim()) + " columns");
}
}  // namespace

namespace {
// One part holding every row: the reductions have nothing to combine.
class Alone final : public ColumnReduction {
 public:
  void sum(double*, std::size_t) override {}
  void max(double*, std::size_t) override {}
};

constexpr double kNone = -std::numeric_limits<double>::infinity();
}  // namespace

Normalisation Normalisation::fit(const Eigen::MatrixXd& Y) {
  Alone alone;
  return fit_parts(Y, 0, alone);
}

Normalisation Normalisation::fit_parts(const Eigen::MatrixXd& Y, Eigen::Index first_row, ColumnReduction& reduce) {
  using Eigen::Index;
  const Index rows = Y.rows();
  // The parts must agree on the column count (an empty part has no say): the largest
  // and, negated, the smallest over the parts, then the rows of all of them.
  double cols[2] = {rows > 0 ? static_cast<double>(Y.cols()) : kNone, rows > 0 ? -static_cast<double>(Y.cols()) : kNone};
  reduce.max(cols, 2);
  double count = static_cast<double>(rows);
  reduce.sum(&count, 1);
  if (cols[0] != -cols[1])
    throw Error("Normalisation::fit: the parts of the rows have " + std::to_string(static_cast<long>(-cols[1])) + " and " +
                std::to_string(static_cast<long>(cols[0])) + " columns");
  const Index D = cols[0] == kNone ? Y.cols() : static_cast<Index>(cols[0]);
  const auto N = static_cast<Index>(count);
  if (N < 2)
    throw Error("Normalisation::fit: need at least 2 rows for a standard deviation, got a " + std::to_string(N) +
                " x " + std::to_string(D) + " matrix");

  // Pass 1, every column at once, then summed or maximised over the parts: the first
  // non-finite value's row (negated, so that the maximum is the first row), the largest
  // and the negated smallest value, the sum.
  Eigen::VectorXd highest(3 * D), sums(D);
  for (Index j = 0; j < D; ++j) {
    const auto col = Y.col(j);
    highest(j) = kNone;
    for (Index i = 0; i < rows; ++i)
      if (!std::isfinite(col(i))) {
        highest(j) = -static_cast<double>(first_row + i);
        break;
      }
    highest(D + j) = rows > 0 ? col.maxCoeff() : kNone;
    highest(2 * D + j) = rows > 0 ? -col.minCoeff() : kNone;
    sums(j) = col.sum();
  }
  reduce.max(highest.data(), static_cast<std::size_t>(highest.size()));
  reduce.sum(sums.data(), static_cast<std::size_t>(sums.size()));
  Normalisation n;
  n.bias = sums.transpose() / static_cast<double>(N);
  // Pass 2: the squared deviations from the mean of every part's rows.
  Eigen::VectorXd squares(D);
  for (Index j = 0; j < D; ++j) squares(j) = (Y.col(j).array() - n.bias(j)).square().sum();
  reduce.sum(squares.data(), static_cast<std::size_t>(squares.size()));

  // The value at row `row` of the whole in column j: the part holding it sends it.
  const auto value_at = [&](Index row, Index j) {
    double v = row >= first_row && row < first_row + rows ? Y(row - first_row, j) : 0.0;
    reduce.sum(&v, 1);
    return v;
  };
  // Column by column, the first failure as fit() of the whole would find it.
  n.scale.resize(D);
  for (Index j = 0; j < D; ++j) {
    const auto where = [&] { return "Normalisation::fit: column " + std::to_string(j) + " (0-based) of " + std::to_string(D); };
    if (highest(j) != kNone) {
      const auto row = static_cast<Index>(-highest(j));
      throw Error(where() + " has the non-finite value " + std::to_string(value_at(row, j)) + " in row " + std::to_string(row));
    }
    // Exactly constant: the mean may differ from the value in its last bit, so test the
    // values themselves rather than the computed deviation.
    if (highest(D + j) == -highest(2 * D + j)) {
      n.scale(j) = 1.0;
      n.constant_columns.push_back(static_cast<int>(j));
      continue;
    }
    const double var = squares(j) / static_cast<double>(N - 1);
    n.scale(j) = 1.0 / std::sqrt(var);
    // Finite but absurd values (1e200) overflow the mean or the variance: the scale would
    // be 0 or inf and un-normalising would give NaN far from here.
    if (!std::isfinite(n.bias(j)) || !std::isfinite(var) || !std::isfinite(n.scale(j)) || !(n.scale(j) > 0)) {
      // The first row holding the largest magnitude.
      const double largest = std::max(highest(D + j), highest(2 * D + j));
      double worst = kNone;
      for (Index i = 0; i < rows; ++i)
        if (std::abs(Y(i, j)) == largest) {
          worst = -static_cast<double>(first_row + i);
          break;
        }
      reduce.max(&worst, 1);
      const auto row = static_cast<Index>(-worst);
      throw Error(where() + ": its mean or standard deviation is not a finite, non-zero number (mean " +
                  std::to_string(n.bias(j)) + ", variance " + std::to_string(var) + "); the largest value is " +
                  std::to_string(value_at(row, j)) + " in row " + std::to_string(row));
    }
  }
  return n;
}

Eigen::MatrixXd Normalisation::apply(const Eigen::MatrixXd& Y) const {
  check_cols(*this, Y, "apply");
  return (Y.rowwise() - bias).array().rowwise() * scale.array();
}

Eigen::MatrixXd Normalisation::undo(const Eigen::MatrixXd& Z) const {
  check_cols(*this, Z, "undo");
  return (Z.array().rowwise() / scale.array()).matrix().rowwise() + bias;
}

}  // namespace tclvm::data
