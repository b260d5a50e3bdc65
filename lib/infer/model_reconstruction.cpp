#include "infer/model_reconstruction.h"

#include <cmath>
#include <optional>

#include "infer/model_simulation.h"
#include "model/gpdm_prior.h"
#include "util/error.h"

namespace tclvm::infer {

namespace {
std::string dynamics_activity(model::GpdmPrior& g, const std::string& asked) {
  const auto acts = g.activities();
  std::string list;
  for (const auto& a : acts) list += (list.empty() ? "" : ", ") + a;
  if (asked.empty()) {
    if (acts.size() == 1) return acts[0];
    throw Error("reconstruction: the model has dynamics for several activities (" + list +
                "); say which one links the frames");
  }
  for (const auto& a : acts)
    if (a == asked) return a;
  throw Error("reconstruction: activity '" + asked + "' is not in the model (its activities: " + list + ")");
}
}  // namespace

Reconstruction reconstruct_with_model(model::LatentVariableModel& m, const Eigen::MatrixXd& Y_raw,
                                      const Observed& observed, const ModelReconstructionOptions& o) {
  const Index D = m.Y().cols();
  if (Y_raw.cols() != D)
    throw Error("reconstruction: the data has " + std::to_string(Y_raw.cols()) + " columns, the model " +
                std::to_string(D));
  if (observed.mask.rows() != Y_raw.rows() || observed.mask.cols() != D)
    throw Error("reconstruction: the observed mask is " + std::to_string(observed.mask.rows()) + " x " +
                std::to_string(observed.mask.cols()) + ", the data " + std::to_string(Y_raw.rows()) + " x " +
                std::to_string(D));
  if (o.procedure != "point" && o.procedure != "sequence")
    throw Error("reconstruction: procedure '" + o.procedure + "' (accepted: point, sequence)");
  const auto& norm = m.normalisation();
  // Normalised like the training data; the missing entries are zeroed so nothing can leak.
  Eigen::MatrixXd Y = Y_raw;
  Y.rowwise() -= norm.bias.transpose();
  Y.array().rowwise() *= norm.scale.transpose().array();
  Y = observed.mask.select(Y, Eigen::MatrixXd::Zero(Y.rows(), D));

  // The mapping's posterior; its variance is that of f (white kernel included), the
  // observation noise 1/beta.
  PredictiveState ms;
  m.mapping().posterior(m.X(), ms.inputs, ms.weights, ms.Q);
  const Predictive mapping(m.mapping().kernel(), ms);
  ReconstructionOptions ro;
  ro.iterations = o.iterations;
  ro.noise_variance = std::exp(-m.mapping().log_beta());
  ro.latent_prior_variance = m.config().x_prior_variance;
  Reconstruction r = reconstruct_points(mapping, Y, observed, ms.inputs, ro);
  if (o.procedure == "sequence") {
    model::GpdmPrior& g = model_dynamics(m);
    const std::string activity = dynamics_activity(g, o.activity);
    PredictiveState ds;
    g.posterior(activity, m.X(), ds.inputs, ds.weights, ds.Q);
    model::GpMapping& dg = g.activity_mapping(activity);
    const Predictive dynamics(dg.kernel(), ds);
    DynamicsPredictive dyn;
    dyn.dynamics = &dynamics;
    dyn.noise_variance = std::exp(-dg.log_beta());
    dyn.difference = g.config().difference;
    r = reconstruct_sequence(mapping, dyn, Y, observed, r.X, ro);
  }
  // Back to original units: y / scale + bias.
  r.Y.array().rowwise() /= norm.scale.transpose().array();
  r.Y.rowwise() += norm.bias.transpose();
  r.Y = observed.mask.select(Y_raw, r.Y);
  return r;
}

}  // namespace tclvm::infer
