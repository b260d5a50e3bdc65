#pragma once
// Simulation from a trained model (section 6.4, Figs. 4-5): the model's per-activity GPDM
// dynamics as a mixture whose weights follow a transition schedule (hold `from`, ramp to
// `to`), started from a latent point, and the mapping's posterior mean pose at every
// simulated point (original units).
#include <optional>
#include <string>
#include <vector>

#include "infer/predictive.h"
#include "infer/simulate.h"
#include "priors/gpdm_prior.h"
#include "model/latent_variable_model.h"

namespace tclvm::infer {

struct ModelSimulationOptions {
  // The most steps a simulation takes: each keeps a latent point, a pose and, written out,
  // about 1.2 KB of BVH text (10^6 steps, 9 hours at 30 fps, took 3.3 GB; 10^7 ran out of memory).
  static constexpr Index kMaxSteps = 1'000'000;
  std::string from;              // activity held first
  std::string to;                // activity ramped to (may equal `from`)
  Index steps = 200;             // in [1, kMaxSteps]
  Index transition_start = 60;
  Index transition_length = 60;
  double to_weight = 1;          // weight of `to` after the ramp (< 1: a blend with `from`)
  bool sample = false;
  unsigned seed = 1;
  // What a sampled step draws: "predictive" (the mixture's predictive variance, which
  // grows away from the training data, so a walk off the data keeps going) or "process"
  // (only each dynamics GP's own noise, white + 1/beta) or "free" (that noise on the
  // model's free latent dimensions only; the back-constrained ones, functions of their
  // features such as the phase, follow the mean: sampled motion stays on the learned
  // cycles while its style and speed vary).
  std::string noise = "predictive";
  // Start point; default: the latent point of the first frame of the first training
  // sequence of `from`.
  std::optional<Eigen::RowVectorXd> x0;
};

struct ModelSimulation {
  std::vector<std::string> activities;  // the model's, in weight-column order
  Eigen::MatrixXd weights;              // steps x activities
  Eigen::MatrixXd X;                    // (steps + 1) x q
  Eigen::MatrixXd poses;                // (steps + 1) x D, original units (a heading-frame model's: pose59)
  Eigen::VectorXd variance;             // the mapping's predictive variance per point
};

// The model's dynamics term; tclvm::Error when it has none.
model::GpdmPrior& model_dynamics(model::LatentVariableModel& model);

// Throws for a model without dynamics, for an unknown activity listing the model's, and for
// an unknown noise kind.
ModelSimulation simulate_model(model::LatentVariableModel& model, const ModelSimulationOptions& options);

}  // namespace tclvm::infer
