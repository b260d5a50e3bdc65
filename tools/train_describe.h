#pragma once
// What tclvm train prints about the model before the first iteration.
#include "compute/backend.h"
#include "model/latent_variable_model.h"
#include "train_ranks.h"

namespace tclvm::cli {

// The "model:" line: approximation, q, inducing points, kernel, parameters, backend.
void print_model(const model::LatentVariableModel& m, const compute::Backend& backend);
// Splits the model's rows over the ranks (collective) and prints the "MPI:" line.
void share_rows(TrainRanks& ranks, compute::Backend& backend, model::LatentVariableModel& m);
// The back-constraint, fixed-parameter and dynamics lines (each only where there is one).
void print_structure(const model::LatentVariableModel& m);

}  // namespace tclvm::cli
