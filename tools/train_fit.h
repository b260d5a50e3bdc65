#pragma once
// tclvm train's run: the optional gradient check, L-BFGS with progress lines, and the
// model file written only when it is not worse than what it replaces.
#include "compute/backend.h"
#include "model/latent_variable_model.h"
#include "optimise/lbfgs.h"
#include "train_flags.h"
#include "train_ranks.h"
#include "train_start.h"

namespace tclvm::cli {

// Checks the gradient (--check-gradients: a disagreement throws NumericalError), then
// trains to --iterations with about 20 progress lines, on this process or summed over
// the ranks (after share_rows), whose timing it reports at the end.
optimise::Summary fit(model::LatentVariableModel& m, const TrainFlags& flags, TrainRanks* ranks);

// Prints the summary, writes --out unless no evaluation succeeded or the resumed file
// would get a worse objective, and returns the exit code (130 after an interruption,
// with the command that continues it).
int save_result(model::LatentVariableModel& m, const optimise::Summary& s, const TrainFlags& flags,
                const TrainStart& start);

}  // namespace tclvm::cli
