#pragma once
// Training a LatentVariableModel with L-BFGS: resumes from the model's own training state
// (iterations done), writes checkpoints (the whole model file) every K iterations and on
// SIGINT/SIGTERM, and leaves the best parameters in the model.
#include <functional>
#include <string>

#include "model/latent_variable_model.h"
#include "optimise/lbfgs.h"

namespace tclvm::optimise {

struct TrainOptions {
  LbfgsOptions lbfgs;
  std::string checkpoint_path;  // empty: no checkpoints
  // NLopt minimises the objective divided by N D (see LbfgsOptions::objective_scale),
  // unless lbfgs.objective_scale was set.
  bool scale_by_data_size = true;
  // The objective to minimise in place of the model's own (same parameters, same value):
  // training split across MPI ranks evaluates it there (lib/parallel). Empty: the model's.
  std::function<double(const Eigen::VectorXd& theta, Eigen::VectorXd& grad)> objective;
  // After a run that reached its end, the dynamics' hyperparameters converged with X held
  // (dynamics_fit.h) for at most this many evaluations of the dynamics term; 0: not. Done
  // once: the model records it (training.dynamics_fit), so a resumed finished run does not
  // move them again.
  long dynamics_fit_iterations = 0;
};

Summary train(model::LatentVariableModel& model, const TrainOptions& options,
              const std::function<void(const Progress&)>& progress = {});

}  // namespace tclvm::optimise
