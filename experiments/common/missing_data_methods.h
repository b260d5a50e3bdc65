#pragma once
// The methods of the missing-data experiment. Each one takes the protocol and returns,
// for every missing set, its prediction of the removed part of the test trial (raw
// units, missing_rows x set size). The nearest-neighbour baseline lives here; the
// GP-LVM methods join as further functions of this shape.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "data/missing_data_protocol.h"

namespace tclvm::experiments {

struct Reconstruction {
  std::string method;                    // "nn", "gplvm", ...
  std::optional<int> latent_dim;         // q of a latent-variable model; none for NN
  std::optional<int> inducing;           // inducing points; none for NN
  std::string reconstruction;            // "authors" | "per-frame" | "sequence" for a GP-LVM; "" for NN
  std::string dynamics;                  // the activity whose dynamics it used ("" for none)
  std::optional<unsigned> seed;          // the model's random initialisation; none for NN
  double train_seconds = 0;              // model training time (0: nothing is trained)
  double reconstruct_seconds = 0;        // reconstruction time over all missing sets
  std::vector<Eigen::MatrixXd> predicted;  // one per p.missing_sets, raw units
};

// For every removed frame, the training frame nearest in Euclidean distance over the
// present columns (raw, un-normalised units) gives the removed columns. Ties go to the
// earliest training frame.
Reconstruction nearest_neighbour(const data::MissingDataProtocol& p);
// A diagnostic beside it (method "nn-normalised"): the same, with the distance measured in
// the normalised units the GP-LVM's likelihood weighs the present columns by (every column
// at unit variance), so that how much that weighting alone costs can be seen.
Reconstruction nearest_neighbour_normalised(const data::MissingDataProtocol& p);

// RMS errors in degrees, one per missing set (metrics.h).
std::vector<double> score(const data::MissingDataProtocol& p, const Reconstruction& r);

// The methods the driver accepts, in --help order.
const std::vector<std::string>& accepted_methods();

}  // namespace tclvm::experiments
