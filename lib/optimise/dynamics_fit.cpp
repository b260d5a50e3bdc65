#include "optimise/dynamics_fit.h"

#include <algorithm>

#include "model/fixed_parameters.h"
#include "priors/gpdm_prior.h"
#include "util/error.h"

namespace tclvm::optimise {

DynamicsFit fit_dynamics(model::LatentVariableModel& m, long iterations) {
  DynamicsFit out;
  model::GpdmPrior* dyn = m.find_term<model::GpdmPrior>();
  if (!dyn || iterations <= 0) return out;
  std::vector<std::string> names;
  for (const auto& n : dyn->param_names()) names.push_back("dynamics." + n);  // as the model names them
  // The model's fixed names that are dynamics parameters stay fixed here. Each was checked
  // against the model's full list when it was fixed; one that names no dynamics parameter
  // is about another part of the model, which this stage does not move anyway.
  model::FixedParameters held;
  for (const auto& pattern : m.fixed_names()) {
    try {
      held.fix(pattern, names);
    } catch (const Error&) {
    }
  }
  // Free inducing inputs of the dynamics stay where training left them: the fit is of the
  // hyperparameters (a handful, well determined), not of M x q more coordinates per activity.
  const std::string inducing = "dynamics.*.Z[*";
  if (std::any_of(names.begin(), names.end(), [&](const std::string& n) { return model::name_matches(inducing, n); }))
    held.fix(inducing, names);
  held.index(names);
  if (held.num_free() == 0) return out;
  const Eigen::MatrixXd& X = m.X();
  Eigen::VectorXd full = dyn->params();
  const auto f = [&](const Eigen::VectorXd& free, Eigen::VectorXd& grad) {
    Eigen::VectorXd p = full;
    held.scatter(free, p);
    dyn->set_params(p);
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(X.rows(), X.cols());  // evaluate's gradient path needs one
    Eigen::VectorXd dp = Eigen::VectorXd::Zero(p.size());
    const double v = dyn->evaluate(X, &dX, dp);
    grad = held.gather(dp);
    return v;
  };
  Eigen::VectorXd x = held.gather(full);
  Eigen::VectorXd g;
  out.before = f(x, g);
  LbfgsOptions o;
  o.max_iterations = iterations;
  o.ftol_rel = 1e-12;
  o.objective_scale = 1.0 / static_cast<double>(X.size());  // O(1) gradients, as train() scales
  o.stop_on_signal = false;
  o.checkpoint_on_signal = false;
  out.summary = minimise_lbfgs(f, x, o);
  held.scatter(x, full);
  dyn->set_params(full);
  out.after = out.summary.final_objective;
  out.ran = true;
  return out;
}

}  // namespace tclvm::optimise
