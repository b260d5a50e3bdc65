#include "infer/model_simulation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "infer/model_posterior.h"
#include "mocap/pose59_heading.h"
#include "util/error.h"
#include "util/lists.h"

namespace tclvm::infer {

model::GpdmPrior& model_dynamics(model::LatentVariableModel& model) {
  if (model::GpdmPrior* g = model.find_term<model::GpdmPrior>()) return *g;
  throw Error("simulation: the model has no dynamics (train it with GPDM dynamics, e.g. --dynamics gp)");
}

namespace {
// The dynamics GP's own noise: its white kernel's variance plus 1/beta.
double process_noise_variance(model::GpdmPrior& dyn, const DynamicsPredictive& act, const std::string& activity) {
  const auto& k = dyn.activity_mapping(activity).kernel();
  const auto names = k.param_names();
  const Eigen::VectorXd p = k.params();
  double v = act.noise_variance;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].find("white.variance") != std::string::npos) v += std::exp(p[static_cast<Index>(i)]);
  return v;
}

}  // namespace

ModelSimulation simulate_model(model::LatentVariableModel& model, const ModelSimulationOptions& o) {
  if (o.steps < 1 || o.steps > ModelSimulationOptions::kMaxSteps)
    throw Error("simulation: " + std::to_string(o.steps) + " steps, need 1 to " +
                std::to_string(ModelSimulationOptions::kMaxSteps));
  model::GpdmPrior& dyn = model_dynamics(model);
  ModelSimulation sim;
  sim.activities = dyn.activities();
  const auto index_of = [&](const std::string& a, const char* which) {
    const auto it = std::find(sim.activities.begin(), sim.activities.end(), a);
    if (it == sim.activities.end())
      throw Error(std::string("simulation: --") + which + " activity '" + a + "' is not in the model (its activities: " +
                  join(sim.activities) + ")");
    return static_cast<Index>(it - sim.activities.begin());
  };
  const Index from = index_of(o.from, "from"), to = index_of(o.to, "to");
  const Index A = static_cast<Index>(sim.activities.size());
  sim.weights = transition_schedule(o.steps, A, from, to, o.transition_start, o.transition_length, o.to_weight);

  const Eigen::MatrixXd& X = model.X();
  Eigen::RowVectorXd x0;
  if (o.x0) {
    x0 = *o.x0;
    if (x0.size() != X.cols())
      throw Error("simulation: start point has " + std::to_string(x0.size()) + " coordinates, the latent space " +
                  std::to_string(X.cols()));
    if (!x0.allFinite()) throw Error("simulation: start point contains NaN or Inf");
  } else {
    const auto& seqs = dyn.sequences();
    const auto s = std::find_if(seqs.begin(), seqs.end(), [&](const model::Sequence& q) { return q.activity == o.from; });
    x0 = X.row(s->start);  // exists: `from` is one of the model's activities
  }

  // Each activity's dynamics posterior at the trained latent positions.
  const auto posteriors = dynamics_posteriors(dyn, X);
  const std::vector<DynamicsPredictive>& acts = posteriors->dynamics;
  if (o.noise != "predictive" && o.noise != "process" && o.noise != "free")
    throw Error("simulation: noise '" + o.noise + "' (accepted: predictive, process, free)");
  if (o.sample && o.noise != "predictive") {
    // The mixture's mean step plus the activities' process noise, weighted like the means.
    // "free": only on the free latent dimensions. A back-constrained dimension is a function
    // of its features (the hybrid's two topology dimensions: of the phase), not a latent
    // variable that wanders: noise there pushes the path off the cycle's radius (CMU-35,
    // Fig. 5: out to 2.7x the run cylinder's, at 2.9x the on-data predictive variance),
    // while the style dimension is what a new running style varies.
    Eigen::RowVectorXd on = Eigen::RowVectorXd::Ones(x0.size());
    if (o.noise == "free") {
      on.setZero();
      for (int d : model.free_dims()) on[d] = 1;
    }
    std::vector<Eigen::RowVectorXd> noise(A);
    for (Index a = 0; a < A; ++a) noise[a] = process_noise_variance(dyn, acts[a], sim.activities[a]) * on;
    std::mt19937 rng(o.seed);
    std::normal_distribution<double> normal(0, 1);
    sim.X.resize(o.steps + 1, x0.size());
    sim.X.row(0) = x0;
    for (Index t = 0; t < o.steps; ++t) {
      SimulationOptions one;  // one mean step of the mixture at this step's weights
      const Eigen::MatrixXd step = simulate_latent(acts, sim.X.row(t), sim.weights.row(t), one);
      Eigen::RowVectorXd v = Eigen::RowVectorXd::Zero(x0.size());
      for (Index a = 0; a < A; ++a) v += sim.weights(t, a) * noise[a];
      sim.X.row(t + 1) = step.row(1);
      for (Index d = 0; d < x0.size(); ++d) sim.X(t + 1, d) += std::sqrt(v[d]) * normal(rng);
    }
  } else {
    SimulationOptions so;
    so.sample = o.sample;
    so.seed = o.seed;
    sim.X = simulate_latent(acts, x0, sim.weights, so);
  }
  model.predict(sim.X, sim.poses, sim.variance);
  // A sequence, so a heading-frame model's steps turn back into the protocol's vector here
  // (its heading starts at 0, as a simulation's root does).
  if (model.normalisation().pose_frame == model::PoseFrame::Heading)
    sim.poses = mocap::pose59_from_heading_frame(sim.poses, 0);
  return sim;
}

}  // namespace tclvm::infer
