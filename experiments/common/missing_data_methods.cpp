#include "common/missing_data_methods.h"

#include <limits>

#include "common/metrics.h"
#include "util/error.h"

namespace tclvm::experiments {

namespace {
// Nearest neighbour with each present column's difference multiplied by weight(column).
Reconstruction weighted_nearest_neighbour(const data::MissingDataProtocol& p, const std::string& method,
                                          const Eigen::RowVectorXd& weight) {
  const data::Sequences train = p.training.concatenate();
  Reconstruction r;
  r.method = method;
  for (const auto& set : p.missing_sets) {
    const std::vector<int> present = p.present_columns(set);
    // Present columns of every training frame, gathered once per set.
    Eigen::MatrixXd X(train.Y.rows(), present.size());
    for (std::size_t j = 0; j < present.size(); ++j) X.col(j) = train.Y.col(present[j]) * weight(present[j]);
    Eigen::MatrixXd predicted(p.missing_rows(), set.columns.size());
    for (long row = 0; row < p.missing_rows(); ++row) {
      Eigen::RowVectorXd y(present.size());
      for (std::size_t j = 0; j < present.size(); ++j)
        y(j) = p.test.Y(p.missing_from + row, present[j]) * weight(present[j]);
      Eigen::Index best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < X.rows(); ++i) {
        const double d = (X.row(i) - y).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      for (std::size_t j = 0; j < set.columns.size(); ++j) predicted(row, j) = train.Y(best, set.columns[j]);
    }
    r.predicted.push_back(std::move(predicted));
  }
  return r;
}
}  // namespace

Reconstruction nearest_neighbour(const data::MissingDataProtocol& p) {
  return weighted_nearest_neighbour(p, "nn", Eigen::RowVectorXd::Ones(p.test.Y.cols()));
}

Reconstruction nearest_neighbour_normalised(const data::MissingDataProtocol& p) {
  return weighted_nearest_neighbour(p, "nn-normalised", p.normalisation.scale);
}

std::vector<double> score(const data::MissingDataProtocol& p, const Reconstruction& r) {
  if (r.predicted.size() != p.missing_sets.size())
    throw Error("score: method " + r.method + " gave " + std::to_string(r.predicted.size()) + " predictions for " +
                std::to_string(p.missing_sets.size()) + " missing sets");
  std::vector<double> rms;
  for (std::size_t s = 0; s < p.missing_sets.size(); ++s) rms.push_back(missing_rms_degrees(p, p.missing_sets[s], r.predicted[s]));
  return rms;
}

const std::vector<std::string>& accepted_methods() {
  static const std::vector<std::string> m = {"nn", "gplvm", "all"};
  return m;
}

}  // namespace tclvm::experiments
