#include "optimise/train.h"

#include <algorithm>

#include "optimise/dynamics_fit.h"
#include "util/error.h"

namespace tclvm::optimise {

Summary train(model::LatentVariableModel& model, const TrainOptions& options,
              const std::function<void(const Progress&)>& progress) {
  options.lbfgs.validate();
  if (options.lbfgs.checkpoint_every > 0 && options.checkpoint_path.empty())
    throw Error("train: checkpoint_every = " + std::to_string(options.lbfgs.checkpoint_every) +
                " needs a checkpoint path");
  Eigen::VectorXd x = model.params();
  if (x.size() == 0)
    throw Error("train: every parameter of the model is held fixed (" + std::to_string(model.fixed_names().size()) +
                " by --fix), nothing is left to train; fix fewer (a glob such as \"mapping.*\" or \"dynamics.*\")");
  // Unless set, give the engine the objective per data value (-log p / (N D)): O(1) gradients.
  LbfgsOptions lbfgs = options.lbfgs;
  if (lbfgs.objective_scale == 1.0 && options.scale_by_data_size)
    lbfgs.objective_scale = 1.0 / static_cast<double>(model.Y().size());
  // Resuming with another engine is allowed (both keep one contract), but the iterates then
  // are not those of one uninterrupted run: the summary says so.
  const std::string engine = to_string(resolve_engine(lbfgs.engine, x.size()));
  const std::string trained_by = model.training.iterations > 0 && model.training.optimiser.empty()
                                     ? to_string(LbfgsEngine::Nlopt)  // files from before the own engine
                                     : model.training.optimiser;
  const bool engine_changed = model.training.iterations > 0 && trained_by != engine;
  const long resumed_at = model.training.iterations;
  Function f = options.objective;
  if (!f) f = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& grad) { return model.objective(theta, &grad); };
  Callbacks cb;
  cb.progress = progress;
  if (!options.checkpoint_path.empty())
    cb.checkpoint = [&](const Eigen::VectorXd& xb, long it, double value, CheckpointReason reason) {
      model.set_params(xb);
      model.training.iterations = it;
      model.training.objective = value;
      model.training.segment_length = options.lbfgs.segment_length;
      model.training.termination = reason == CheckpointReason::Signal ? "SIGNAL" : "CHECKPOINT";
      model.training.optimiser = engine;
      model.save(options.checkpoint_path);
    };
  Summary s = minimise_lbfgs(f, x, lbfgs, cb, model.training.iterations);
  if (engine_changed)
    s.message += "; resumed with the " + engine + " L-BFGS engine where " + trained_by + " made the first " +
                 std::to_string(resumed_at) + " iterations (it continues correctly, not bit for bit as one engine would)";
  model.training.optimiser = engine;
  model.set_params(x);
  model.training.iterations = s.iterations;
  model.training.objective = s.final_objective;
  model.training.segment_length = options.lbfgs.segment_length;
  model.training.termination = s.termination;
  Summary out = s;
  const bool finished = !s.interrupted && !s.objective_failed();
  // Under MPI (options.objective) rank 0 holds the whole model, as one process does: the fit
  // runs there, on its own dynamics term, while the other ranks wait for the next call.
  if (options.dynamics_fit_iterations > 0 && finished && model.training.dynamics_fit == 0) {
    const DynamicsFit fit = fit_dynamics(model, options.dynamics_fit_iterations);
    if (fit.ran) {
      // Only the dynamics term moved: the objective falls by what it gained.
      out.final_objective -= fit.before - fit.after;
      model.training.objective = out.final_objective;
      model.training.dynamics_fit = std::max<long>(1, fit.summary.iterations);
    }
  }
  return out;
}

}  // namespace tclvm::optimise
