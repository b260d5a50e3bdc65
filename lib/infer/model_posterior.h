#pragma once
// What reconstruction and simulation read from a trained model: the mapping's posterior
// (its inputs are the per-frame procedure's candidates), the noise of the mapping, the
// latent prior, and each activity's dynamics posterior -- built in one place at the
// trained parameters and latent positions.
#include <memory>
#include <string>
#include <vector>

#include "infer/reconstruct.h"
#include "priors/gpdm_prior.h"
#include "model/latent_variable_model.h"

namespace tclvm::infer {

// Each activity's dynamics posterior (in dyn.activities() order) at latent positions X.
// `dynamics[k].dynamics` points into `predictives`: keep both together.
struct DynamicsPosteriors {
  std::vector<std::string> activities;
  std::vector<Predictive> predictives;
  std::vector<DynamicsPredictive> dynamics;
  DynamicsPosteriors() = default;
  DynamicsPosteriors(const DynamicsPosteriors&) = delete;  // the pointers would dangle
  DynamicsPosteriors& operator=(const DynamicsPosteriors&) = delete;
};
std::unique_ptr<DynamicsPosteriors> dynamics_posteriors(model::GpdmPrior& dynamics, const Eigen::MatrixXd& X);

struct ModelPosterior {
  std::unique_ptr<Predictive> mapping;
  Eigen::MatrixXd candidates;              // the mapping's posterior inputs (inducing points)
  ReconstructionOptions options;           // noise 1/beta and the model's latent prior
  std::unique_ptr<DynamicsPosteriors> dynamics;  // null without a dynamics term
  // The mapping's learned output scales s (1 x D, GpMapping::output_scales; ones without
  // them). `mapping` predicts in normalised units; a likelihood of observations must weigh
  // column j by s_j^2, as observation_model() arranges.
  Eigen::RowVectorXd output_scales;
};
ModelPosterior model_posterior(model::LatentVariableModel& model);

// The mapping as a likelihood of normalised observations sees it: column j's mean and
// observations multiplied by c_j = s_j w_j (s the learned output scales, w further weights
// such as the metric's; ones: none), so that its residual weighs c_j^2 against the noise.
// The reconstruction procedures run on `mapping` and to_model(Y); from_model() takes their
// completed Y back to normalised units.
struct ObservationModel {
  Predictive mapping;
  Eigen::RowVectorXd c;
  Eigen::MatrixXd to_model(const Eigen::MatrixXd& Y) const { return Y * c.asDiagonal(); }
  Eigen::MatrixXd from_model(const Eigen::MatrixXd& Y) const { return Y * c.cwiseInverse().asDiagonal(); }
};
ObservationModel observation_model(const ModelPosterior& posterior, const Eigen::RowVectorXd& weights);
// The same with no further weights: the model's own (w = 1).
ObservationModel observation_model(const ModelPosterior& posterior);

}  // namespace tclvm::infer
