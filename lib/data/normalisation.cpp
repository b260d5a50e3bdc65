#include "data/normalisation.h"

#include <cmath>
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

Normalisation Normalisation::fit(const Eigen::MatrixXd& Y) {
  if (Y.rows() < 2)
    throw Error("Normalisation::fit: need at least 2 rows for a standard deviation, got a " + std::to_string(Y.rows()) +
                " x " + std::to_string(Y.cols()) + " matrix");
  Normalisation n;
  n.bias.resize(Y.cols());
  n.scale.resize(Y.cols());
  for (Eigen::Index j = 0; j < Y.cols(); ++j) {
    const auto col = Y.col(j);
    const auto where = [&] { return "Normalisation::fit: column " + std::to_string(j) + " (0-based) of " + std::to_string(Y.cols()); };
    for (Eigen::Index i = 0; i < Y.rows(); ++i)
      if (!std::isfinite(col(i)))
        throw Error(where() + " has the non-finite value " + std::to_string(col(i)) + " in row " + std::to_string(i));
    n.bias(j) = col.mean();
    // Exactly constant: the mean may differ from the value in its last bit, so test the
    // values themselves rather than the computed deviation.
    if (col.maxCoeff() == col.minCoeff()) {
      n.scale(j) = 1.0;
      n.constant_columns.push_back(static_cast<int>(j));
      continue;
    }
    const double var = (col.array() - n.bias(j)).square().sum() / static_cast<double>(Y.rows() - 1);
    n.scale(j) = 1.0 / std::sqrt(var);
    // Finite but absurd values (1e200) overflow the mean or the variance: the scale would
    // be 0 or inf and un-normalising would give NaN far from here.
    if (!std::isfinite(n.bias(j)) || !std::isfinite(var) || !std::isfinite(n.scale(j)) || !(n.scale(j) > 0)) {
      Eigen::Index worst = 0;
      col.cwiseAbs().maxCoeff(&worst);
      throw Error(where() + ": its mean or standard deviation is not a finite, non-zero number (mean " +
                  std::to_string(n.bias(j)) + ", variance " + std::to_string(var) + "); the largest value is " +
                  std::to_string(col(worst)) + " in row " + std::to_string(worst));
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
