#pragma once
// The protocol's metric: over the removed frames and columns,
// err = (y_true - y_pred) / scale (normalised units back to radians) * 180 / pi,
// reported as sqrt(mean(err^2)), the RMS error in degrees.
#include <Eigen/Dense>

#include "data/missing_data_protocol.h"

namespace tclvm::experiments {

// y_true and y_pred normalised, R x C; scale the C columns' scale. tclvm::Error on shapes.
double rms_error_degrees(const Eigen::MatrixXd& y_true_normalised, const Eigen::MatrixXd& y_pred_normalised,
                         const Eigen::RowVectorXd& scale);

// The removed part of the test trial: rows missing_from.., the set's columns (raw units).
Eigen::MatrixXd removed_values(const data::MissingDataProtocol& p, const data::MissingSet& set);

// RMS error in degrees of a prediction of the removed part, given in raw (un-normalised)
// units as removed_values() holds them: both are normalised with the training
// statistics, then scored as above.
double missing_rms_degrees(const data::MissingDataProtocol& p, const data::MissingSet& set, const Eigen::MatrixXd& predicted_raw);

}  // namespace tclvm::experiments
