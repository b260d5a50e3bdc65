#include "common/metrics.h"

#include <cmath>
#include <numbers>
#include <string>

#include "util/error.h"

namespace tclvm::experiments {

double rms_error_degrees(const Eigen::MatrixXd& y_true, const Eigen::MatrixXd& y_pred, const Eigen::RowVectorXd& scale) {
  if (y_true.rows() != y_pred.rows() || y_true.cols() != y_pred.cols() || y_true.cols() != scale.size())
    throw Error("rms_error_degrees: y_true " + std::to_string(y_true.rows()) + " x " + std::to_string(y_true.cols()) +
                ", y_pred " + std::to_string(y_pred.rows()) + " x " + std::to_string(y_pred.cols()) + ", scale of " +
                std::to_string(scale.size()) + ": expected equal shapes and one scale per column");
  if (y_true.size() == 0) throw Error("rms_error_degrees: no values to score");
  const Eigen::ArrayXXd err = ((y_true - y_pred).array().rowwise() / scale.array()) * (180.0 / std::numbers::pi);
  return std::sqrt(err.square().mean());
}

Eigen::MatrixXd removed_values(const data::MissingDataProtocol& p, const data::MissingSet& set) {
  const long R = p.missing_rows();
  Eigen::MatrixXd v(R, set.columns.size());
  for (long r = 0; r < R; ++r)
    for (std::size_t j = 0; j < set.columns.size(); ++j) v(r, j) = p.test.Y(p.missing_from + r, set.columns[j]);
  return v;
}

double missing_rms_degrees(const data::MissingDataProtocol& p, const data::MissingSet& set, const Eigen::MatrixXd& predicted_raw) {
  const Eigen::MatrixXd truth = removed_values(p, set);
  if (predicted_raw.rows() != truth.rows() || predicted_raw.cols() != truth.cols())
    throw Error("missing_rms_degrees (" + set.name + "): expected a " + std::to_string(truth.rows()) + " x " +
                std::to_string(truth.cols()) + " prediction, got " + std::to_string(predicted_raw.rows()) + " x " +
                std::to_string(predicted_raw.cols()));
  Eigen::RowVectorXd bias(set.columns.size()), scale(set.columns.size());
  for (std::size_t j = 0; j < set.columns.size(); ++j) {
    bias(j) = p.normalisation.bias(set.columns[j]);
    scale(j) = p.normalisation.scale(set.columns[j]);
  }
  const Eigen::MatrixXd t = (truth.rowwise() - bias).array().rowwise() * scale.array();
  const Eigen::MatrixXd y = (predicted_raw.rowwise() - bias).array().rowwise() * scale.array();
  return rms_error_degrees(t, y, scale);
}

}  // namespace tclvm::experiments
