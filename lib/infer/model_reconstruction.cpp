#include "infer/model_reconstruction.h"

#include "infer/model_posterior.h"
#include "util/error.h"
#include "util/lists.h"

namespace tclvm::infer {

namespace {
// The dynamics to use: the one asked for, the only one, or the one that explains the
// complete frames best (choose_dynamics, whose choice is returned too).
std::size_t dynamics_index(const ModelPosterior& post, const Predictive& mapping, const ModelReconstructionOptions& o,
                           const Eigen::MatrixXd& Y, const Observed& observed, std::optional<DynamicsChoice>& choice) {
  const std::string& asked = o.activity;
  const auto& acts = post.dynamics->activities;
  if (!asked.empty()) {
    for (std::size_t k = 0; k < acts.size(); ++k)
      if (acts[k] == asked) return k;
    throw Error("reconstruction: activity '" + asked + "' is not in the model (its activities: " + join(acts) + ")");
  }
  if (acts.size() == 1) return 0;
  try {
    choice = choose_dynamics(mapping, post.dynamics->dynamics, Y, observed, post.candidates, post.options,
                             {o.dynamics_choice, o.dynamics_starts});
  } catch (const Error& e) {
    throw Error("reconstruction: " + std::string(e.what()) + " (or name the activity: " + join(acts) + ")");
  }
  return choice->chosen;
}
}  // namespace

ModelReconstruction reconstruct_with_model(model::LatentVariableModel& m, const Eigen::MatrixXd& Y_raw,
                                           const Observed& observed, const ModelReconstructionOptions& o) {
  const Index D = m.Y().cols();
  if (Y_raw.cols() != D)
    throw Error("reconstruction: the data has " + std::to_string(Y_raw.cols()) + " columns, the model " +
                std::to_string(D));
  if (observed.mask.rows() != Y_raw.rows() || observed.mask.cols() != D)
    throw Error("reconstruction: the observed mask is " + std::to_string(observed.mask.rows()) + " x " +
                std::to_string(observed.mask.cols()) + ", the data " + std::to_string(Y_raw.rows()) + " x " +
                std::to_string(D));
  const auto& norm = m.normalisation();
  // Normalised like the training data; the missing entries are zeroed so nothing can leak.
  const Eigen::MatrixXd Yn = (Y_raw.rowwise() - norm.bias.transpose()).array().rowwise() * norm.scale.transpose().array();
  ModelPosterior post = model_posterior(m);
  post.options.iterations = o.iterations;
  // In the units the mapping was trained in (its learned output scales, if any).
  const ObservationModel om = observation_model(post);
  const Predictive& mapping = om.mapping;
  const Eigen::MatrixXd Y = om.to_model(observed.mask.select(Yn, Eigen::MatrixXd::Zero(Y_raw.rows(), D)));
  ModelReconstruction out;
  const DynamicsPredictive* dyn = nullptr;
  if (needs_dynamics(o.procedure) || o.dynamics_starts) {
    if (!post.dynamics)
      throw Error("reconstruction: " +
                  (o.dynamics_starts ? std::string("the dynamics' starts need")
                                     : "procedure '" + to_string(o.procedure) + "' needs") +
                  " the model's dynamics (train with dynamics, or use per-frame)");
    const std::size_t k = dynamics_index(post, mapping, o, Y, observed, out.choice);
    out.activities = post.dynamics->activities;
    out.activity = out.activities[k];
    dyn = &post.dynamics->dynamics[k];
  }
  // After dynamics_index: the evidence's reconstructions start as published, validation's under
  // each candidate's dynamics.
  if (o.dynamics_starts) post.options.start_dynamics = dyn;
  if (o.procedure == Procedure::PerFrame) {
    out.result = reconstruct_points(mapping, Y, observed, post.candidates, post.options);
  } else if (o.procedure == Procedure::Authors) {
    out.result = reconstruct_authors(mapping, *dyn, Y, observed, post.candidates, post.options);
  } else {
    const Reconstruction start = reconstruct_points(mapping, Y, observed, post.candidates, post.options);
    out.result = reconstruct_sequence(mapping, *dyn, Y, observed, start.X, post.options);
  }
  // Back to original units (y / scale + bias); present entries exactly as given.
  Eigen::MatrixXd& R = out.result.Y;
  R = om.from_model(R);
  R = (R.array().rowwise() / norm.scale.transpose().array()).matrix().rowwise() + norm.bias.transpose();
  R = observed.mask.select(Y_raw, R);
  return out;
}

}  // namespace tclvm::infer
