#pragma once
// Missing-data reconstruction with a trained model (lib/infer/reconstruct.h on the model's
// posteriors, infer/model_posterior.h), for any pattern of missing values and in the
// model's original units: what Python's Model.reconstruct runs on a NaN-marked array.
#include <optional>
#include <string>
#include <vector>

#include "infer/dynamics_choice.h"
#include "infer/procedure.h"
#include "infer/reconstruct.h"
#include "model/latent_variable_model.h"

namespace tclvm::infer {

struct ModelReconstructionOptions {
  Procedure procedure = Procedure::Authors;  // infer/procedure.h
  // The activity whose dynamics link the frames; "" = the one whose dynamics explain the
  // complete frames best (choose_dynamics), or the model's only one.
  std::string activity;
  long iterations = 200;  // L-BFGS evaluations per frame (per-frame) or of the joint optimisation
  // Start the frames on the path of inducing points chosen for the whole sequence under the
  // dynamics (ReconstructionOptions::start_dynamics; beyond the paper), any procedure.
  bool dynamics_starts = false;
  // How the dynamics are chosen when no activity is named (infer/dynamics_choice.h).
  DynamicsCriterion dynamics_choice = DynamicsCriterion::Evidence;
};

struct ModelReconstruction {
  Reconstruction result;   // X (T x q), Y (T x D, original units; present entries as given)
  std::string activity;    // the dynamics used ("" for per-frame without dynamics_starts)
  // What chose them, when they were chosen among several (no activity named).
  std::optional<DynamicsChoice> choice;
  std::vector<std::string> activities;  // the model's dynamics, in the choice's order
};

// Y_raw: T x D in original units, D the model's; entries where observed.mask is false are
// never read (a column absent from every frame is filled in every frame; a frame with every
// other column is complete). Throws naming the shape or activity that is wrong, or the dynamics a procedure lacks.
ModelReconstruction reconstruct_with_model(model::LatentVariableModel& model, const Eigen::MatrixXd& Y_raw,
                                           const Observed& observed, const ModelReconstructionOptions& options);

}  // namespace tclvm::infer
