#include "model/model_builder.h"

#include <cstdlib>

#include "constraints/kernel_back_constraint.h"
#include "constraints/mlp_back_constraint.h"
#include "covariance/rbf.h"
#include "util/error.h"

namespace tclvm::model {

BackConstraintSpec BackConstraintSpec::parse(const std::string& text) {
  BackConstraintSpec s;
  const auto bad = [&](const std::string& why) {
    return Error("back-constraint '" + text + "': " + why + " (accepted: none, rbf:INVERSE_WIDTH, mlp:HIDDEN_UNITS)");
  };
  if (text == "none") return s;
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw bad("no parameter");
  s.kind = text.substr(0, colon);
  const std::string value = text.substr(colon + 1);
  char* end = nullptr;
  if (s.kind == "rbf") {
    s.inverse_width = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(s.inverse_width > 0)) throw bad("the inverse width must be a number > 0");
  } else if (s.kind == "mlp") {
    const long h = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || h < 1 || h > 10000) throw bad("the hidden units must be an integer in [1, 10000]");
    s.hidden_units = static_cast<int>(h);
  } else {
    throw bad("unknown kind '" + s.kind + "'");
  }
  return s;
}

std::string BackConstraintSpec::str() const {
  if (kind == "rbf") return "rbf:" + std::to_string(inverse_width);
  if (kind == "mlp") return "mlp:" + std::to_string(hidden_units);
  return "none";
}

ModelSpec ModelSpec::published_table1(Index q, Index M) {
  ModelSpec s;
  s.model.latent_dim = q;
  s.model.inducing = M;
  s.model.tie_inducing = true;            // Z = X[round(linspace(1, N, M))]
  s.model.init = "pca";
  s.model.mapping.approx = "fitc";
  s.model.mapping.kernel = "sum(rbf,bias,white)";
  s.model.mapping.beta = 1e3;
  s.back_constraint.kind = "mlp";
  s.back_constraint.hidden_units = 10;
  s.dynamics = "gp-fitc";
  s.dynamics_config.inducing = M;
  s.dynamics_config.difference = true;    // outputs x[t+1] - x[t]
  s.dynamics_config.kernel = "sum(rbf,white)";
  s.dynamics_config.inverse_width = 0.2;
  s.dynamics_config.rbf_variance = 0.01;
  s.dynamics_config.white_variance = 0.95;
  s.dynamics_config.learn_hyperparameters = true;
  return s;
}

std::unique_ptr<LatentVariableModel> build_model(compute::Backend& backend, const ModelSpec& spec,
                                                 const Eigen::MatrixXd& Y, Normalisation normalisation,
                                                 const std::vector<Sequence>& sequences) {
  auto m = std::make_unique<LatentVariableModel>(backend, spec.model, Y, std::move(normalisation));
  const Index q = spec.model.latent_dim;
  std::vector<int> all(q);
  for (Index d = 0; d < q; ++d) all[d] = static_cast<int>(d);
  constraints::BackConstraintSet bc;
  if (spec.back_constraint.kind == "mlp") {
    bc.add(std::make_unique<constraints::MlpBackConstraint>(all, Y, spec.back_constraint.hidden_units, spec.model.seed));
  } else if (spec.back_constraint.kind == "rbf") {
    bc.add(std::make_unique<constraints::KernelBackConstraint>(
        all, Y, std::make_unique<covariance::Rbf>(Y.cols(), spec.back_constraint.inverse_width)));
  } else if (spec.back_constraint.kind != "none") {
    throw Error("model: back-constraint kind '" + spec.back_constraint.kind + "' (accepted: none, rbf, mlp)");
  }
  if (!bc.empty()) m->set_back_constraints(std::move(bc));
  if (spec.dynamics != "none") {
    DynamicsConfig dc = spec.dynamics_config;
    if (spec.dynamics == "gp") dc.approx = "full";
    else if (spec.dynamics == "gp-fitc") dc.approx = "fitc";
    else throw Error("model: dynamics '" + spec.dynamics + "' (accepted: none, gp, gp-fitc)");
    if (sequences.empty()) throw Error("model: dynamics need the training sequences and their activities");
    Index total = 0;
    for (const auto& s : sequences) total = std::max(total, s.start + s.length);
    if (total != Y.rows())
      throw Error("model: the sequences cover " + std::to_string(total) + " rows, the data has " + std::to_string(Y.rows()));
    m->add_term(std::make_unique<GpdmPrior>(backend, dc, sequences, m->X()));
  }
  return m;
}

}  // namespace tclvm::model
