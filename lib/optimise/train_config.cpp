#include "optimise/train_config.h"

#include <cmath>
#include <limits>

#include "data/normalisation.h"
#include "mocap/text.h"
#include "priors/gpdm_prior.h"
#include "model/kernel_spec.h"
#include "model/options.h"
#include "util/error.h"
#include "util/flag_range.h"

namespace tclvm::optimise {

void TrainConfig::validate(bool activity_labels) const {
  // Ranges first, each naming its flag (the option parser would wrap -1 into an unsigned
  // seed, an int NLopt limit past 2^31 - 1); both front ends check before reading data.
  const long int_max = std::numeric_limits<int>::max();
  if (iterations < 1 || iterations > int_max)
    throw Error("--iterations " + std::to_string(iterations) + ": must be in [1, " + std::to_string(int_max) + "]");
  if (latent_dim < 1) throw Error("--latent-dim " + std::to_string(latent_dim) + ": must be >= 1");
  if (inducing < 1) throw Error("--inducing " + std::to_string(inducing) + ": must be >= 1");
  if (dynamics_inducing < 1) throw Error("--dynamics-inducing " + std::to_string(dynamics_inducing) + ": must be >= 1");
  if (checkpoint_every < 0)
    throw Error("--checkpoint-every " + std::to_string(checkpoint_every) + ": must be >= 0 (0: only at the end)");
  if (dynamics_fit < 0)
    throw Error("--dynamics-fit " + std::to_string(dynamics_fit) + ": must be >= 0 (0: no fit after training)");
  if (restart_every < -1)
    throw Error("--restart-every " + std::to_string(restart_every) + ": must be >= 0 (0: one L-BFGS run)");
  if (restart_every == 0 && checkpoint_every > 0)
    throw Error("--checkpoint-every " + std::to_string(checkpoint_every) +
                " with --restart-every 0: checkpoints are written where L-BFGS restarts; give --restart-every K "
                "dividing it, or no --checkpoint-every");
  if (restart_every > 0 && checkpoint_every > 0 && checkpoint_every % restart_every != 0)
    throw Error("--checkpoint-every " + std::to_string(checkpoint_every) + " is not a multiple of --restart-every " +
                std::to_string(restart_every) + " (checkpoints are written where L-BFGS restarts)");
  // The noise precision of data normalised to unit variance: outside [1e-8, 1e8] the noise
  // variance is absurd and exp(log beta) overflows during training (1e-300 ended at inf).
  if (!(beta >= 1e-8 && beta <= 1e8))
    throw Error("--beta " + mocap::text::format_double(beta) + ": must be in [1e-8, 1e8] (noise precision of unit-variance data)");
  seed_from_flag(seed);
  parse_lbfgs_engine(optimiser, "--optimiser");
  model::parse_approximation(approx, "--approx");
  model::parse_initialisation(init, "--init");
  model::parse_inducing_placement(inducing_placement, "--inducing-placement");
  if (model::parse_dynamics(dynamics, "--dynamics") == model::Dynamics::None && (dynamics_diff || fixed_dynamics || activity_labels))
    throw Error("--dynamics-diff, --fixed-dynamics and --activities need --dynamics gp or gp-fitc");
  model::BackConstraintSpec::parse(back_constraint);
  try {
    model::make_kernel(kernel, latent_dim);
  } catch (const Error& e) {
    throw Error("--kernel '" + kernel + "': " + e.what());
  }
}

void TrainConfig::check_resume() const {
  if (!fix.empty()) throw Error("--fix cannot change what a resumed model holds fixed (it is in the model file)");
}

void TrainConfig::check_resume_against(const model::LatentVariableModel& m, const std::string& file,
                                       const std::set<std::string>& given, const OptionNames& names) const {
  const model::ModelConfig& c = m.config();
  const auto contradicts = [&](const char* field, const std::string& asked, const std::string& stored) {
    if (given.count(field) && asked != stored)
      throw Error(names.option(field) + " " + asked + " contradicts the model being resumed (" + file + " has " +
                  stored + "); drop it, or train a new model without " + names.resume);
  };
  // A switch names what the file has: tclvm train gives one only on (--learn-scales), Python
  // also off (learn_scales=False).
  const auto contradicts_switch = [&](const char* field, bool asked, bool stored, const std::string& has,
                                      const std::string& has_not) {
    if (given.count(field) && asked != stored)
      throw Error(names.option(field) + (asked ? "" : " false") + " contradicts the model being resumed (" + file +
                  " has " + (stored ? has : has_not) + "); drop it, or train a new model without " + names.resume);
  };
  contradicts("latent_dim", std::to_string(latent_dim), std::to_string(c.latent_dim));
  contradicts("approx", approx, model::to_string(c.mapping.approx));
  if (c.mapping.approx == model::Approximation::Fitc)
    contradicts("inducing", std::to_string(inducing), std::to_string(c.inducing));
  contradicts("init", init, model::to_string(c.init));
  contradicts("inducing_placement", inducing_placement, model::to_string(c.inducing_placement));
  contradicts("seed", std::to_string(seed), std::to_string(c.seed));
  contradicts("beta", mocap::text::format_double(beta), mocap::text::format_double(c.mapping.beta));
  contradicts_switch("free_inducing", free_inducing, !c.tie_inducing, "free inducing points", "tied inducing points");
  contradicts_switch("no_hyperprior", no_hyperprior, !c.mapping.hyperprior, "no eq. 5 hyperprior", "the eq. 5 hyperprior");
  contradicts_switch("no_latent_prior", no_latent_prior, !(c.x_prior_variance > 0), "no latent prior",
                     "the N(0, I) latent prior");
  contradicts_switch("learn_scales", learn_scales, c.mapping.learn_scales, "learned output scales",
                     "no learned output scales");
  for (const char* field : {"kernel", "dynamics", "dynamics_inducing", "dynamics_diff", "fixed_dynamics", "back_constraint"})
    if (given.count(field))
      throw Error(names.option(field) + " cannot be given with " + names.resume + ": the model being resumed (" + file +
                  ") keeps its own kernel, dynamics and back-constraint; drop it");
}

model::ModelSpec TrainConfig::model_spec() const {
  model::ModelSpec spec;
  spec.back_constraint = model::BackConstraintSpec::parse(back_constraint);
  spec.dynamics = model::parse_dynamics(dynamics, "--dynamics");
  spec.dynamics_config.inducing = dynamics_inducing;
  spec.dynamics_config.difference = dynamics_diff;
  spec.dynamics_config.learn_hyperparameters = !fixed_dynamics;
  spec.dynamics_config.hyperprior = !no_hyperprior;
  model::ModelConfig& c = spec.model;
  c.latent_dim = latent_dim;
  c.inducing = inducing;
  c.tie_inducing = !free_inducing;
  c.inducing_placement = model::parse_inducing_placement(inducing_placement, "--inducing-placement");
  c.init = model::parse_initialisation(init, "--init");
  c.seed = static_cast<unsigned>(seed);  // validate() checked the range
  c.mapping.approx = model::parse_approximation(approx, "--approx");
  c.mapping.kernel = kernel;
  c.mapping.beta = beta;
  c.mapping.hyperprior = !no_hyperprior;
  c.mapping.learn_scales = learn_scales;
  c.x_prior_variance = no_latent_prior ? 0 : 1;
  return spec;
}

TrainConfig TrainConfig::published_table1(Eigen::Index q, Eigen::Index M) {
  const model::ModelSpec s = model::ModelSpec::published_table1(q, M);
  TrainConfig c;
  c.latent_dim = s.model.latent_dim;
  c.inducing = s.model.inducing;
  c.free_inducing = !s.model.tie_inducing;
  c.inducing_placement = model::to_string(s.model.inducing_placement);
  c.approx = model::to_string(s.model.mapping.approx);
  c.kernel = s.model.mapping.kernel;
  c.init = model::to_string(s.model.init);
  c.beta = s.model.mapping.beta;
  c.no_hyperprior = !s.model.mapping.hyperprior;
  c.learn_scales = s.model.mapping.learn_scales;
  c.no_latent_prior = s.model.x_prior_variance == 0;
  c.dynamics = model::to_string(s.dynamics);
  c.dynamics_diff = s.dynamics_config.difference;
  c.dynamics_inducing = s.dynamics_config.inducing;
  c.fixed_dynamics = !s.dynamics_config.learn_hyperparameters;
  c.back_constraint = s.back_constraint.str();
  c.restart_every = 0;  // one L-BFGS run: the driver's optimise::TrainOptions
  return c;
}

long TrainConfig::segment_length() const {
  if (restart_every >= 0) return restart_every;
  return checkpoint_every > 0 ? checkpoint_every : kDefaultSegmentLength;
}

TrainOptions TrainConfig::train_options(const std::string& checkpoint_path) const {
  TrainOptions o;
  o.lbfgs.max_iterations = iterations;
  o.lbfgs.engine = parse_lbfgs_engine(optimiser, "--optimiser");
  o.lbfgs.segment_length = segment_length();
  o.lbfgs.checkpoint_every = checkpoint_every;
  o.checkpoint_path = checkpoint_path;
  o.dynamics_fit_iterations = dynamics_fit;
  return o;
}

std::unique_ptr<model::LatentVariableModel> TrainConfig::build(compute::Backend& backend, const Eigen::MatrixXd& Y_raw,
                                                               const std::vector<Eigen::Index>& lengths,
                                                               const std::vector<std::string>& activities,
                                                               model::PoseFrame frame) const {
  const auto norm = data::Normalisation::fit(Y_raw);
  return build_normalised(backend, norm.apply(Y_raw), norm, lengths, activities, frame);
}

std::unique_ptr<model::LatentVariableModel> TrainConfig::build_normalised(compute::Backend& backend,
                                                                          const Eigen::MatrixXd& Y,
                                                                          const data::Normalisation& norm,
                                                                          const std::vector<Eigen::Index>& lengths,
                                                                          const std::vector<std::string>& activities,
                                                                          model::PoseFrame frame) const {
  auto m = model::build_model(backend, model_spec(), Y,
                              model::Normalisation{norm.bias.transpose(), norm.scale.transpose(), frame},
                              model::make_sequences(lengths, activities));
  for (const auto& name : fix) m->fix(name);  // after the terms: their names exist now
  return m;
}

}  // namespace tclvm::optimise
