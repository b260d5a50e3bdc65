#include "infer/model_simulation.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace tclvm::infer {

model::GpdmPrior& model_dynamics(model::LatentVariableModel& model) {
  for (const auto& t : model.terms())
    if (auto* g = dynamic_cast<model::GpdmPrior*>(t.get())) return *g;
  throw Error("simulation: the model has no dynamics (train it with GPDM dynamics, e.g. --dynamics gp)");
}

ModelSimulation simulate_model(model::LatentVariableModel& model, const ModelSimulationOptions& o) {
  model::GpdmPrior& dyn = model_dynamics(model);
  ModelSimulation sim;
  sim.activities = dyn.activities();
  const auto index_of = [&](const std::string& a, const char* which) {
    const auto it = std::find(sim.activities.begin(), sim.activities.end(), a);
    if (it == sim.activities.end()) {
      std::string list;
      for (const auto& s : sim.activities) list += (list.empty() ? "" : ", ") + s;
      throw Error(std::string("simulation: --") + which + " activity '" + a + "' is not in the model (its activities: " +
                  list + ")");
    }
    return static_cast<Index>(it - sim.activities.begin());
  };
  const Index from = index_of(o.from, "from"), to = index_of(o.to, "to");
  const Index A = static_cast<Index>(sim.activities.size());
  sim.weights = transition_schedule(o.steps, A, from, to, o.transition_start, o.transition_length);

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
  std::vector<Predictive> predictives;
  predictives.reserve(A);
  std::vector<DynamicsPredictive> acts;
  for (const auto& a : sim.activities) {
    PredictiveState st;
    dyn.posterior(a, X, st.inputs, st.weights, st.Q);
    predictives.emplace_back(dyn.activity_mapping(a).kernel(), std::move(st));
  }
  for (Index a = 0; a < A; ++a) {
    auto& gp = dyn.activity_mapping(sim.activities[a]);
    acts.push_back({&predictives[a], std::exp(-gp.log_beta()), dyn.config().difference});
  }
  SimulationOptions so;
  so.sample = o.sample;
  so.seed = o.seed;
  sim.X = simulate_latent(acts, x0, sim.weights, so);
  model.predict(sim.X, sim.poses, sim.variance);
  return sim;
}

}  // namespace tclvm::infer
