#pragma once
// What bench_fitc times: the Table 1 data (CMU-35's training set, else a stand-in of its
// shape), the model configuration, and the larger data sets of the scaling runs.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "model/latent_variable_model.h"

namespace tclvm::bench_fitc {

// The normalised training data and what it is, for the workload line.
struct Workload {
  Eigen::MatrixXd Y;
  std::string source;
};

// CMU-35's training set from `data` (else $TCLVM_DATA), or the generated stand-in when there
// is neither; prints the workload line.
Workload load_workload(const std::optional<std::string>& data);

// The Table 1 model with M tied inducing points: q = 3, FITC, rbf+bias+white.
model::ModelConfig table1_config(long M);

// N rows: Y's rows repeated in order, each with N(0, 0.05^2) noise added.
Eigen::MatrixXd tile(const Eigen::MatrixXd& Y, long N, unsigned seed);

}  // namespace tclvm::bench_fitc
