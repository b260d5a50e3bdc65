#pragma once
// The training trials of tclvm train's --data.
#include <string>
#include <vector>

#include "data/dataset.h"
#include "train_ranks.h"

namespace tclvm::cli {

// The training trials --data names: AMC files, a CMU-35 folder's, or the embedded
// generated gait (data::load_training_set); `source` says which, for the "data:" line.
// With ranks, this rank reads only its block of them (balanced by file size, or frames)
// and gets only those (the caller normalises and gathers them: TrainRanks).
// keep_channels: each trial keeps its channels (Trial::motion), which the heading frame needs.
data::Dataset load_training_data(const std::vector<std::string>& data, const std::string& asf, std::string& source,
                                 TrainRanks* ranks, bool keep_channels = false);

}  // namespace tclvm::cli
