#pragma once
// The dynamics' hyperparameters converged with the latent points held (a stage after the
// joint training). 1000 joint L-BFGS evaluations of the published model leave them far from
// their optimum: on CMU-35 the run dynamics keep a white (noise) variance of ~0.03 where the
// steps they model are ~1e-5, about 6000 nats of objective short. A dynamics that noisy
// explains any sequence a little and none well, so the evidence that picks a test
// sequence's activity (infer/reconstruct.h choose_dynamics) chose the walk dynamics for
// every run. Only the dynamics term depends on its hyperparameters, so the stage evaluates
// that term alone (a few milliseconds an evaluation) and the mapping is untouched.
#include "model/latent_variable_model.h"
#include "optimise/lbfgs.h"

namespace tclvm::optimise {

struct DynamicsFit {
  bool ran = false;          // false: the model has no dynamics or nothing of it is free
  double before = 0, after = 0;  // the dynamics term's value
  Summary summary;
};

// Minimises the model's GPDM term over its free kernel hyperparameters (the model's --fix
// names and free dynamics inducing inputs are held) at the model's current X, for at most
// `iterations` evaluations; the best point is left in the model.
DynamicsFit fit_dynamics(model::LatentVariableModel& model, long iterations);

}  // namespace tclvm::optimise
