#pragma once
// The worker processes of a crossval run: each trains the model of one held-out trial and
// writes that trial's rows, so that trials run side by side and a crash loses one trial.
#include <cstddef>
#include <vector>

#include "crossval/flags.h"
#include "crossval/trials.h"

namespace tclvm::crossval {

// Runs `todo` in up to --jobs worker processes, a line per trial as it ends (its scores,
// or that it failed; elapsed time and ETA); returns how many failed.
int run_trials(const Plan& plan, const Flags& flags, const std::vector<std::size_t>& todo);

}  // namespace tclvm::crossval
