#pragma once
// A validation set for choices the paper leaves open (the number of inducing points M):
// training trials held out, each with the missing-data task on it, so that nothing is
// chosen by looking at the test trial.
#include <vector>

#include "data/missing_data_protocol.h"

namespace tclvm::experiments {

// The training set less its last `count` trials of the test trial's activity; for each
// held-out trial the missing-data task with its second half removed (from row T/2 on,
// as the test trial 35_29 has frames 63-124 of 124 removed), the normalisation refitted
// on the remaining trials. tclvm::Error naming the flag when there are not enough trials.
std::vector<data::MissingDataProtocol> validation_tasks(const data::MissingDataProtocol& p, int count);

}  // namespace tclvm::experiments
