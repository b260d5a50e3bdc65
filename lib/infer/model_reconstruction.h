#pragma once
// Missing-data reconstruction with a trained model (lib/infer/reconstruct.h on the
// model's own posteriors), in the model's original units: what Python's
// Model.reconstruct runs on a NaN-marked array.
#include <string>

#include "infer/reconstruct.h"
#include "model/latent_variable_model.h"

namespace tclvm::infer {

struct ModelReconstructionOptions {
  std::string procedure = "point";  // "point" (the authors', per frame) | "sequence" (needs dynamics)
  std::string activity;             // sequence: the activity whose dynamics link the frames
                                    // (default: the model's only one; an error when it has several)
  long iterations = 200;            // L-BFGS evaluations per frame (point) or in all (sequence)
};

// Y_raw: T x D in original units, D the model's; entries where observed.mask is false are
// never read. The mapping's noise is the trained 1/beta, the latent prior the model's.
// Returns X (T x q) and Y (T x D, original units: present entries as given, missing ones
// the posterior mean). Throws naming the shape, procedure or activity that is wrong.
Reconstruction reconstruct_with_model(model::LatentVariableModel& model, const Eigen::MatrixXd& Y_raw,
                                      const Observed& observed, const ModelReconstructionOptions& options);

}  // namespace tclvm::infer
