#include "model/model_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "constraints/kernel_back_constraint.h"
#include "constraints/mlp_back_constraint.h"
#include "covariance/periodic.h"
#include "covariance/rbf.h"
#include "covariance/transition.h"
#include "model/locally_linear_term.h"
#include "util/error.h"
#include "util/lists.h"

namespace tclvm::model {

BackConstraintSpec BackConstraintSpec::parse(const std::string& text, const std::string& where) {
  BackConstraintSpec s;
  const auto bad = [&](const std::string& why) {
    return Error(where + " '" + text + "': " + why + " (accepted: none, rbf:INVERSE_WIDTH, mlp:HIDDEN_UNITS)");
  };
  if (text == "none") return s;
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw bad("no parameter");
  const std::string kind = text.substr(0, colon), value = text.substr(colon + 1);
  const auto k = find_name(kBackConstraintKinds, kind);
  if (!k || *k == BackConstraintKind::None) throw bad("unknown kind '" + kind + "'");
  s.kind = *k;
  char* end = nullptr;
  switch (s.kind) {
    case BackConstraintKind::Rbf:
      s.inverse_width = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !(s.inverse_width > 0)) throw bad("the inverse width must be a number > 0");
      break;
    case BackConstraintKind::Mlp: {
      const long h = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || h < 1 || h > 10000) throw bad("the hidden units must be an integer in [1, 10000]");
      s.hidden_units = static_cast<int>(h);
      break;
    }
    case BackConstraintKind::None:
      break;
  }
  return s;
}

std::string BackConstraintSpec::str() const {
  switch (kind) {
    case BackConstraintKind::Rbf: return to_string(kind) + ":" + std::to_string(inverse_width);
    case BackConstraintKind::Mlp: return to_string(kind) + ":" + std::to_string(hidden_units);
    case BackConstraintKind::None: break;
  }
  return to_string(kind);
}

ModelSpec ModelSpec::published_table1(Index q, Index M) {
  ModelSpec s;
  s.model.latent_dim = q;
  s.model.inducing = M;
  s.model.tie_inducing = true;            // Z = X[round(linspace(1, N, M))]
  s.model.init = Initialisation::Pca;
  s.model.mapping.approx = Approximation::Fitc;
  s.model.mapping.kernel = "sum(rbf,bias,white)";
  s.model.mapping.beta = 1e3;
  // The authors' objective (GPmat fgplvmLogLikelihood with gpDynamics): the mapping's and
  // the dynamics' log likelihoods and nothing else. Their toolbox puts no Gaussian prior on
  // the latent points when a dynamics model is present (it is an `elseif`) and no prior on
  // any GP's hyperparameters. Both priors pull towards a small latent space (the Gaussian's
  // |X|^2 / 2 is least at X = 0; ln alpha_i on the dynamics' variances rewards shrinking
  // them with X), on top of the dynamics' own log-determinant, which already does.
  s.model.x_prior_variance = 0;
  s.model.mapping.hyperprior = false;
  s.back_constraint.kind = BackConstraintKind::Mlp;
  s.back_constraint.hidden_units = 10;
  s.dynamics = Dynamics::GpFitc;
  s.dynamics_config.inducing = M;
  s.dynamics_config.difference = true;    // outputs x[t+1] - x[t]
  s.dynamics_config.kernel = "sum(rbf,white)";
  s.dynamics_config.inverse_width = 0.2;
  s.dynamics_config.rbf_variance = 0.01;
  s.dynamics_config.white_variance = 0.95;
  s.dynamics_config.learn_hyperparameters = true;
  s.dynamics_config.hyperprior = false;
  return s;
}


const std::vector<std::string>& ModelSpec::paper_figure_kinds() {
  static const std::vector<std::string> k = {"gpdm", "ll", "ll-topology", "ll-topology-transitions", "bc-rbf",
                                             "bc-topology", "bc-topology-transitions", "hybrid"};
  return k;
}

ModelSpec ModelSpec::paper_figure(const std::string& kind) {
  const auto& kinds = paper_figure_kinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
    throw Error("model kind '" + kind + "' (accepted: " + join(kinds) + ")");
  ModelSpec s;
  s.model.latent_dim = 3;
  s.model.init = Initialisation::Pca;
  s.model.mapping.approx = Approximation::Full;
  s.model.mapping.kernel = "sum(rbf,bias,white)";
  s.model.mapping.beta = 1e2;
  s.dynamics = Dynamics::Gp;
  // Each activity's own dynamics GP x[t] -> x[t+1] (section 6.4) with fixed, smooth
  // hyperparameters (length scale 1, noise 1e-2): learned ones shrink the length scale and
  // the noise until mean simulation falls off the data between activities (measured on
  // Fig. 4: a run then never reaches the walks; at length scale 0.5 the mean stops on a
  // fixed point). Length scale 1 is about the cylinders' radius (0.58-0.59 on CMU-35 and
  // the generated gait); at 2, wider than a whole cycle, the dynamics were nearly linear
  // over it and the generated gait's mean walk came out damped (Fig. 4 knee range 78 % of
  // a walk's at its speed, now 85 %; figures --figure 3 prints it).
  s.dynamics_config.difference = false;
  s.dynamics_config.kernel = "sum(rbf,white)";
  s.dynamics_config.inverse_width = 1.0;
  s.dynamics_config.rbf_variance = 1.0;
  s.dynamics_config.white_variance = 1e-2;
  s.dynamics_config.learn_hyperparameters = false;
  const bool transitions = kind.find("transitions") != std::string::npos;
  // A strong prior: the locally linear residuals scale with the latent coordinates, and the
  // fixed dynamics reward a small latent space, so at sigma^2 = 1e-2 the phase dimensions
  // shrank to a tenth of the style dimension and then fitted the poses' frame-to-frame
  // noise (roughness 1.1-1.2 on CMU Fig. 2, against 0.28-0.62 at 1e-6; figures --figure 2
  // prints it).
  s.locally_linear.sigma2 = 1e-6;
  if (kind.rfind("ll", 0) == 0) {
    const bool topology = kind != "ll";
    s.locally_linear.dims = {{0, Features::Pose, transitions},
                             {1, topology ? Features::CosPhase : Features::Pose, transitions},
                             {2, topology ? Features::SinPhase : Features::Pose, transitions}};
  } else if (kind == "gpdm") {
    // Fig. 1(a): the plain GPDM, nothing but the mapping and the dynamics.
  } else if (kind == "bc-rbf") {
    s.dim_back_constraints = {{{0, 1, 2}, Features::Pose, 0.02, false}};
  } else if (kind.rfind("bc-topology", 0) == 0) {
    s.dim_back_constraints = {{{0}, Features::Pose, 0.02, transitions},
                              {{1}, Features::CosPhase, 4.0, transitions},
                              {{2}, Features::SinPhase, 4.0, transitions}};
    // (f): the transition similarity replaces the others at the contacts. Added to them, as
    // the paper writes it, it moved the same-foot contacts of walks and runs by under 10 %
    // (CMU Fig. 2: right 1.49, left 1.15 against 1.44, 1.25 without it).
    for (auto& b : s.dim_back_constraints) b.transitions_replace = transitions;
  } else {  // hybrid: LLE for the style, back-constraints for the content (section 6.3)
    s.locally_linear.dims = {{0, Features::Pose, false}};
    s.dim_back_constraints = {{{1}, Features::CosPhase, 4.0, true}, {{2}, Features::SinPhase, 4.0, true}};
    // 16 neighbours, not 8: with 8 a frame's neighbours are its own trial's adjacent frames
    // and the strong prior makes the style dimension one constant per activity (generated
    // gait: the runs' between-trial SD 0.001), so every run maps to the average run and
    // Fig. 5 cannot vary its speed; 16 reach the same phase of the other trials, which the
    // style dimension then keeps apart (SD 0.046; Fig. 5's speed varies 21 %), though not
    // in order of speed (figures --figure 3 prints both).
    s.locally_linear.neighbours = 16;
  }
  return s;
}

namespace {
bool uses_phase(Features features) { return features != Features::Pose; }

// A per-row quantity of the gait that must be positive and finite for every row.
void require_positive_rows(const Eigen::VectorXd& v, Index N, const std::string& who, const std::string& what,
                           const std::string& unit) {
  if (v.size() != N)
    throw Error("model: " + who + " needs the " + what + " of every row: it has " + std::to_string(v.size()) +
                " entries, the data " + std::to_string(N) + " rows");
  for (Index r = 0; r < N; ++r)
    if (!(v[r] > 0) || !std::isfinite(v[r]))
      throw Error("model: " + who + ": the " + what + " of row " + std::to_string(r) + " is " + std::to_string(v[r]) +
                  " (" + unit + " must be > 0)");
}

void require_gait(const GaitKnowledge& gait, Index N, const std::string& who, bool transitions,
                  Features features = Features::Pose) {
  if (gait.empty()) throw Error("model: " + who + " needs the gait knowledge (phase and transition sets)");
  if (gait.phase.size() != N)
    throw Error("model: the gait phase has " + std::to_string(gait.phase.size()) + " entries, the data " +
                std::to_string(N) + " rows");
  if (is_gait_style(features)) require_positive_rows(gait.cycle_rate, N, who, "cycle rate", "gait cycles per frame");
  if (features == Features::GaitSpeed)
    require_positive_rows(gait.step_length, N, who, "step length", "the root's mean step per frame");
  if (transitions) {
    if (gait.transitions.empty()) throw Error("model: " + who + " needs transition sets, none given");
    for (std::size_t s = 0; s < gait.transitions.size(); ++s) {
      if (gait.transitions[s].empty()) throw Error("model: transition set " + std::to_string(s) + " is empty");
      for (Index r : gait.transitions[s])
        if (r < 0 || r >= N)
          throw Error("model: transition set " + std::to_string(s) + " names row " + std::to_string(r) +
                      " of " + std::to_string(N));
    }
  }
}

Eigen::MatrixXd phase_feature(const GaitKnowledge& gait, Features features) {
  return features == Features::CosPhase ? Eigen::MatrixXd(gait.phase.array().cos().matrix())
                                 : Eigen::MatrixXd(gait.phase.array().sin().matrix());
}

// Features::GaitStyle: (w log(cadence / its mean), cos phase, sin phase) per row. Cadence
// tells walks from runs whoever moves (walks 0.87-0.91, runs 1.32-1.34 strides/s on CMU-35
// and every generated subject: people of other leg lengths move at like Froude numbers, so
// their cadences differ by the square root of their leg lengths' ratio, a few per cent), and
// the poses do not: they differ more between people than between one person's walks and
// runs. The phase makes a frame's neighbours the same moment of the cycle in trials of like
// cadence. w = 2 puts walks and runs (log 1.5 = 0.41 apart) 0.8 apart, beyond the phase
// spacing of 16 neighbours (about 0.5), so no neighbourhood joins a walk to a run, while
// trials within 10-20 % of one cadence share neighbourhoods.
// Features::GaitSpeed adds w log(speed / its mean), the trial's mean root step per frame, at
// the cadence's weight: within an activity the trials' cadences are alike (the generated
// runs' within 2 %), so the cadence cannot order them; their speeds differ by up to 25 %
// (8.4-10.6 km/h), and with the speed a frame's neighbours are the same moment of trials of
// like speed, and the style dimension orders the runs by it (three generated subjects:
// correlation 0.90 with the trial's speed, against 0.09 on the cadence alone).
constexpr double kGaitStyleCadenceWeight = 2.0, kGaitStyleSpeedWeight = 2.0;
Eigen::MatrixXd gait_style_features(const GaitKnowledge& gait, Features features) {
  const Eigen::ArrayXd log_rate = gait.cycle_rate.array().log();
  const bool speed = features == Features::GaitSpeed;
  Eigen::MatrixXd F(gait.phase.size(), speed ? 4 : 3);
  F.col(0) = kGaitStyleCadenceWeight * (log_rate - log_rate.mean()).matrix();
  F.col(1) = gait.phase.array().cos().matrix();
  F.col(2) = gait.phase.array().sin().matrix();
  if (speed) {
    const Eigen::ArrayXd log_speed = gait.step_length.array().log();
    F.col(3) = kGaitStyleSpeedWeight * (log_speed - log_speed.mean()).matrix();
  }
  return F;
}

void check_dim(int d, Index q, const std::string& who) {
  if (d < 0 || d >= q)
    throw Error("model: " + who + " names latent dimension " + std::to_string(d) + " of q = " + std::to_string(q));
}

// The frame index t of the transition similarity (eq. 6). Where the transitions replace the
// other similarities: each row's frame, the trials laid end to end `gap` frames apart, so
// that no gate around a transition frame reaches into the next trial. The row index did: a
// trial cut at heel strikes begins and ends on a contact, next to the neighbouring trial's,
// and at a walk -> run boundary those are of different feet (on CMU Fig. 2 a right and a
// left contact one row apart), so one was pinned part way to the other's point (right
// contact gap 0.44 instead of 0). The gap is 10 of the RBF's widths (exp(-50) ~ 2e-22).
// Where the similarities add (the hybrid's phase dimensions) the row index stays: the
// neighbouring contacts then only add to a set's common offset, and the hybrid's Fig. 4 and
// 5 were measured with it (with the trials apart, CMU-35 + two generated subjects' Fig. 4
// froze its legs: a sensitivity of the simulations, issue #13).
Eigen::MatrixXd transition_frame_index(Index N, const std::vector<Sequence>& sequences, double inverse_width,
                                       bool trials_apart) {
  const double gap = trials_apart ? std::ceil(10.0 / std::sqrt(inverse_width)) : 0.0;
  std::vector<char> starts(static_cast<std::size_t>(N), 0);
  for (const Sequence& s : sequences)
    if (s.start > 0 && s.start < N) starts[static_cast<std::size_t>(s.start)] = 1;
  Eigen::MatrixXd t(N, 1);
  double offset = 0;
  for (Index r = 0; r < N; ++r) {
    if (starts[static_cast<std::size_t>(r)]) offset += gap;
    t(r, 0) = static_cast<double>(r) + offset;
  }
  return t;
}

// Per-dimension back-constraints (section 6.1) with their features.
constraints::BackConstraintSet dim_back_constraints(const ModelSpec& spec, const Eigen::MatrixXd& Y,
                                                    const std::vector<Sequence>& sequences,
                                                    const GaitKnowledge& gait) {
  constraints::BackConstraintSet set;
  const Index N = Y.rows();
  for (std::size_t i = 0; i < spec.dim_back_constraints.size(); ++i) {
    const auto& b = spec.dim_back_constraints[i];
    const std::string who = "back-constraint " + std::to_string(i);
    if (uses_phase(b.features) || b.transitions)
      require_gait(gait, N, who, b.transitions, b.features);
    std::vector<constraints::SimilarityTerm> terms;
    if (b.features == Features::Pose) {
      terms.push_back({Y, std::make_unique<covariance::Rbf>(Y.cols(), b.inverse_width)});
    } else if (is_gait_style(b.features)) {
      Eigen::MatrixXd F = gait_style_features(gait, b.features);
      terms.push_back({F, std::make_unique<covariance::Rbf>(F.cols(), b.inverse_width)});
    } else {
      // The periodic similarity takes the phase itself and embeds it (cos or sin).
      const auto embedding = b.features == Features::CosPhase ? covariance::Periodic::Embedding::Cos
                                                       : covariance::Periodic::Embedding::Sin;
      terms.push_back({Eigen::MatrixXd(gait.phase), std::make_unique<covariance::Periodic>(embedding, b.inverse_width)});
    }
    if (b.transitions) {
      const Eigen::MatrixXd t = transition_frame_index(N, sequences, b.transition_inverse_width, b.transitions_replace);
      std::vector<std::vector<double>> sets;
      for (const auto& s : gait.transitions) {
        sets.emplace_back();
        for (Index r : s) sets.back().push_back(t(r, 0));
      }
      terms.push_back({t, std::make_unique<covariance::TransitionSimilarity>(sets, b.transition_inverse_width,
                                                                            b.transition_variance)});
    }
    set.add(std::make_unique<constraints::KernelBackConstraint>(
        b.dims, std::move(terms),
        b.transitions_replace ? constraints::KernelBackConstraint::Combination::TransitionsReplace
                              : constraints::KernelBackConstraint::Combination::Sum));
  }
  return set;
}

// The locally linear prior with per-dimension features and transitions (sections 5.1, 6.2).
std::unique_ptr<LocallyLinearTerm> locally_linear_term(const ModelSpec& spec, const Eigen::MatrixXd& Y,
                                                       const GaitKnowledge& gait) {
  const auto& ll = spec.locally_linear;
  std::vector<int> dims;
  std::vector<priors::SparseMatrix> weights;
  for (std::size_t i = 0; i < ll.dims.size(); ++i) {
    const auto& d = ll.dims[i];
    const std::string who = "locally linear prior on dimension " + std::to_string(d.dim);
    if (uses_phase(d.features) || d.transitions)
      require_gait(gait, Y.rows(), who, d.transitions, d.features);
    priors::LocallyLinearOptions o;
    o.neighbours = ll.neighbours;
    o.regularisation = ll.regularisation;
    o.zeta = ll.zeta;
    if (d.transitions)
      for (const auto& s : gait.transitions) o.transition_sets.emplace_back(s.begin(), s.end());
    const Eigen::MatrixXd F = d.features == Features::Pose        ? Y
                              : is_gait_style(d.features)         ? gait_style_features(gait, d.features)
                                                                  : phase_feature(gait, d.features);
    dims.push_back(d.dim);
    weights.push_back(priors::locally_linear_weights(F, o));
  }
  return std::make_unique<LocallyLinearTerm>(priors::LocallyLinearPrior(dims, std::move(weights), ll.sigma2));
}

// Latent dimensions carrying a phase feature start on the circle (ModelSpec::phase_initialisation).
void initialise_phase_dims(LatentVariableModel& m, const ModelSpec& spec, const GaitKnowledge& gait) {
  Eigen::MatrixXd X = m.X();
  bool changed = false;
  const auto sd_of = [](const Eigen::VectorXd& v) {
    const Eigen::VectorXd c = v.array() - v.mean();
    return std::sqrt(c.squaredNorm() / std::max<Index>(1, c.size() - 1));
  };
  const auto put = [&](int d, Features features) {
    if (features == Features::Pose) return;
    const bool style = is_gait_style(features);
    require_gait(gait, X.rows(), "a " + to_string(features) + " latent dimension", false, features);
    const double sd = std::max(1e-3, sd_of(X.col(d)));
    if (style) {
      // The style dimension starts along the cadence, walks at one end and runs at the other
      // for every person: from PCA's column, which holds people apart as much as activities,
      // the strong prior (sigma^2 = 1e-6) moves whole activities too stiffly to sort them
      // (three generated subjects: walk-run gap 0.01, walks and runs mixed). The optimiser
      // keeps about the gap it starts with, so the scale is chosen: a quarter of PCA's, which
      // starts walks and runs about a cylinder's radius apart (0.57 on three generated
      // subjects), inside the dynamics' length scale 1. At PCA's own scale they end 1.96
      // apart, and Fig. 4's run -> walk crosses two length scales of empty latent space:
      // the legs freeze (knee range 17 % of a walk's, against 56 % at a quarter).
      const Eigen::VectorXd f = gait_style_features(gait, features).col(0);  // the cadence
      X.col(d) = 0.25 * sd / std::max(1e-12, sd_of(f)) * (f.array() - f.mean()).matrix();
    } else {
      X.col(d) = sd * phase_feature(gait, features);
    }
    changed = true;
  };
  for (const auto& b : spec.dim_back_constraints)
    for (int d : b.dims) put(d, b.features);
  for (const auto& d : spec.locally_linear.dims) put(d.dim, d.features);
  if (changed) m.set_X(X);
}
}  // namespace

void ModelSpec::validate() const {
  const Index q = model.latent_dim;
  std::vector<int> lle_dims;
  for (const auto& d : locally_linear.dims) {
    const std::string who = "locally linear prior on dimension " + std::to_string(d.dim);
    check_dim(d.dim, q, who);
    if (std::find(lle_dims.begin(), lle_dims.end(), d.dim) != lle_dims.end())
      throw Error("model: " + who + " given twice");
    lle_dims.push_back(d.dim);
  }
  if (!dim_back_constraints.empty() && back_constraint.kind != BackConstraintKind::None)
    throw Error("model: back-constraint '" + back_constraint.str() +
                "' on every dimension and per-dimension back-constraints given together");
  for (std::size_t i = 0; i < dim_back_constraints.size(); ++i) {
    const auto& b = dim_back_constraints[i];
    const std::string who = "back-constraint " + std::to_string(i);
    if (b.dims.empty()) throw Error("model: " + who + " has no latent dimensions");
    for (int d : b.dims) check_dim(d, q, who);
    if (!(b.inverse_width > 0)) throw Error("model: " + who + ": inverse width must be > 0");
    if (b.transitions && (!(b.transition_inverse_width > 0) || !(b.transition_variance > 0)))
      throw Error("model: " + who + ": transition inverse width and variance must be > 0");
    if (b.transitions_replace && !b.transitions)
      throw Error("model: " + who + ": transitions replacing the similarity at the transition frames needs the "
                  "transition similarity (transitions)");
  }
  // The full GP has no inducing points: a placement asked for would be ignored silently.
  if (model.inducing_placement == InducingPlacement::PerActivity && model.mapping.approx != Approximation::Fitc)
    throw Error("model: inducing placement per-activity places FITC's inducing points; the full GP (approx full) "
                "has none");
}

std::unique_ptr<LatentVariableModel> build_model(compute::Backend& backend, const ModelSpec& spec,
                                                 const Eigen::MatrixXd& Y, Normalisation normalisation,
                                                 const std::vector<Sequence>& sequences) {
  return build_model(backend, spec, Y, std::move(normalisation), sequences, GaitKnowledge{});
}

std::unique_ptr<LatentVariableModel> build_model(compute::Backend& backend, const ModelSpec& spec,
                                                 const Eigen::MatrixXd& Y, Normalisation normalisation,
                                                 const std::vector<Sequence>& sequences,
                                                 const GaitKnowledge& gait) {
  // Identical frames (every column constant) leave nothing to model: PCA, the kernel and
  // the likelihood all degenerate, and training ended "successfully" in a useless model.
  if (Y.rows() > 0 && Y.cols() > 0 && (Y.colwise().maxCoeff() - Y.colwise().minCoeff()).maxCoeff() == 0)
    throw Error("model: all " + std::to_string(Y.rows()) + " frames of the data are identical (every one of the " +
                std::to_string(Y.cols()) + " columns is constant): there is no motion to model");
  spec.validate();
  ModelConfig config = spec.model;
  if (config.inducing_placement == InducingPlacement::PerActivity) {  // FITC's: validate() refuses it otherwise
    std::vector<std::string> activity(static_cast<std::size_t>(Y.rows()));  // "" where no sequence says
    for (const Sequence& s : sequences)
      for (Index t = s.start; t < s.start + s.length && t < Y.rows(); ++t) activity[t] = s.activity;
    if (std::all_of(activity.begin(), activity.end(), [&](const std::string& a) { return a == activity[0]; }))
      throw Error("model: inducing placement per-activity needs the frames' activity labels, at least two (the "
                  "data's, or --activities / activities=); every frame here is '" + activity[0] +
                  "', for which it is the evenly spaced placement");
    config.inducing_frames = per_activity_inducing_frames(activity, config.inducing);
  }
  auto m = std::make_unique<LatentVariableModel>(backend, config, Y, std::move(normalisation));
  const Index q = spec.model.latent_dim;
  std::vector<int> all(q);
  for (Index d = 0; d < q; ++d) all[d] = static_cast<int>(d);
  if (spec.phase_initialisation) initialise_phase_dims(*m, spec, gait);
  if (!spec.locally_linear.dims.empty()) m->add_term(locally_linear_term(spec, Y, gait));
  constraints::BackConstraintSet bc;
  if (!spec.dim_back_constraints.empty()) {
    bc = dim_back_constraints(spec, Y, sequences, gait);
  } else if (spec.back_constraint.kind == BackConstraintKind::Mlp) {
    bc.add(std::make_unique<constraints::MlpBackConstraint>(all, Y, spec.back_constraint.hidden_units, spec.model.seed));
  } else if (spec.back_constraint.kind == BackConstraintKind::Rbf) {
    bc.add(std::make_unique<constraints::KernelBackConstraint>(
        all, Y, std::make_unique<covariance::Rbf>(Y.cols(), spec.back_constraint.inverse_width)));
  }
  if (!bc.empty()) m->set_back_constraints(std::move(bc));
  if (spec.dynamics != Dynamics::None) {
    DynamicsConfig dc = spec.dynamics_config;
    dc.approx = spec.dynamics == Dynamics::Gp ? Approximation::Full : Approximation::Fitc;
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
