#pragma once
// Where tclvm train starts from: the model of --resume, or a new one built from --data.
#include <memory>

#include "compute/backend.h"
#include "model/latent_variable_model.h"
#include "train_flags.h"
#include "train_ranks.h"

namespace tclvm::cli {

struct TrainStart {
  std::unique_ptr<model::LatentVariableModel> model;  // null on a rank other than 0: it only serves
  double resumed_objective = 0;                       // what the resumed file holds (0: a new model)
  long resumed_iterations = 0;
};

// Loads --resume, checks that the flags do not contradict it and that --iterations asks
// for more; prints the "resuming" line (and a note when the segment length changed).
TrainStart resume_training(const TrainFlags& flags, compute::Backend& backend);

// Reads --data (this rank's block of it), labels --activities and builds the model on
// rank 0; prints the "data:" line.
TrainStart start_training(const TrainFlags& flags, compute::Backend& backend, TrainRanks* ranks);

}  // namespace tclvm::cli
