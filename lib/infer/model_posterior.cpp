#include "infer/model_posterior.h"

#include <cmath>

#include "util/error.h"

namespace tclvm::infer {

std::unique_ptr<DynamicsPosteriors> dynamics_posteriors(model::GpdmPrior& dyn, const Eigen::MatrixXd& X) {
  auto out = std::make_unique<DynamicsPosteriors>();
  out->activities = dyn.activities();
  out->predictives.reserve(out->activities.size());  // no reallocation: dynamics point into it
  for (const auto& a : out->activities) {
    PredictiveState st;
    dyn.posterior(a, X, st.inputs, st.weights, st.Q);
    model::GpMapping& gp = dyn.activity_mapping(a);
    out->predictives.emplace_back(gp.kernel(), std::move(st));
    out->dynamics.push_back({&out->predictives.back(), std::exp(-gp.log_beta()), dyn.config().difference});
  }
  return out;
}

ModelPosterior model_posterior(model::LatentVariableModel& m) {
  ModelPosterior p;
  // The variance from Q is that of f (the white kernel included through k(x, x)); the
  // observation noise is 1/beta.
  PredictiveState ms;
  m.mapping().posterior(m.X(), ms.inputs, ms.weights, ms.Q);
  p.candidates = ms.inputs;
  p.mapping = std::make_unique<Predictive>(m.mapping().kernel(), std::move(ms));
  p.options.noise_variance = std::exp(-m.mapping().log_beta());
  p.options.latent_prior_variance = m.config().x_prior_variance;
  if (model::GpdmPrior* g = m.find_term<model::GpdmPrior>()) p.dynamics = dynamics_posteriors(*g, m.X());
  p.output_scales = m.mapping().output_scales();
  return p;
}

ObservationModel observation_model(const ModelPosterior& p, const Eigen::RowVectorXd& weights) {
  if (weights.size() != p.output_scales.size())
    throw Error("observation model: " + std::to_string(weights.size()) + " column weights for " +
                std::to_string(p.output_scales.size()) + " outputs");
  const Eigen::RowVectorXd c = p.output_scales.cwiseProduct(weights);
  if (!(c.array() > 0).all() || !c.allFinite()) throw Error("observation model: a column weight is not finite and > 0");
  return {p.mapping->with_output_scales(c), c};
}

ObservationModel observation_model(const ModelPosterior& p) {
  return observation_model(p, Eigen::RowVectorXd::Ones(p.output_scales.size()));
}

}  // namespace tclvm::infer
