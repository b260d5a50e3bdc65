#include "common/gplvm_method.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>

#include "compute/make_backend.h"
#include "model/device_choice.h"
#include "infer/dynamics_choice.h"
#include "infer/model_posterior.h"
#include "infer/procedure.h"
#include "infer/predictive.h"
#include "infer/reconstruct.h"
#include "priors/gpdm_prior.h"
#include "model/model_info.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "util/error.h"

namespace tclvm::experiments {

using Eigen::Index;

int published_inducing(int q) { return q == 4 ? 200 : 100; }

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One line per choice of dynamics: what chose it, each candidate's number, the trial's label.
void log_choice(std::ostream& log, const data::MissingDataProtocol& p, const std::vector<std::string>& acts,
                const infer::DynamicsChoice& c, const std::string& set) {
  const bool per_set = c.criterion == infer::DynamicsCriterion::Validation;
  log << "  dynamics for " << p.test.name << (per_set ? " (" + set + ")" : "") << ": " << acts[c.chosen] << " ("
      << infer::describe(c, acts) << "; labelled " << (p.test.activity.empty() ? "-" : p.test.activity) << ")\n"
      << std::flush;
}

// The per-frame procedure from the `starts` best candidates of each frame (by the
// likelihood of its present columns, as reconstruct_points ranks them), each optimised;
// the best optimum is kept. starts = 1 is reconstruct_points itself.
infer::Reconstruction multistart_points(const infer::Predictive& mapping, const Eigen::MatrixXd& Y,
                                        const infer::Observed& observed, const Eigen::MatrixXd& candidates,
                                        const infer::ReconstructionOptions& ro, int starts) {
  if (starts <= 1) return infer::reconstruct_points(mapping, Y, observed, candidates, ro);
  const Index T = Y.rows(), C = candidates.rows(), q = candidates.cols();
  infer::Reconstruction out;
  out.X.resize(T, q);
  for (Index t = 0; t < T; ++t) {
    infer::Observed one;
    one.mask = observed.mask.row(t);
    const Eigen::MatrixXd y = Y.row(t);
    const Eigen::VectorXd scores = infer::candidate_scores(mapping, ro.noise_variance, y.row(0), one.mask.row(0),
                                                           candidates, ro.latent_prior_variance);
    std::vector<std::pair<double, Index>> ranked;
    for (Index c = 0; c < C; ++c) ranked.push_back({scores[c], c});
    std::sort(ranked.begin(), ranked.end());
    double best = INFINITY;
    for (Index k = 0; k < std::min<Index>(starts, C); ++k) {
      const Eigen::MatrixXd start = candidates.row(ranked[k].second);
      const infer::Reconstruction r = infer::reconstruct_points(mapping, y, one, start, ro);
      if (r.objective < best) best = r.objective, out.X.row(t) = r.X.row(0);
    }
    out.objective += best;
  }
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  mapping.predict(out.X, mean, var);
  out.Y = observed.mask.select(Y, mean);
  return out;
}

}  // namespace

struct TrainedGplvm::State {
  GplvmOptions options;
  data::Normalisation normalisation;
  std::unique_ptr<compute::Backend> backend;
  std::unique_ptr<model::LatentVariableModel> model;
  double train_seconds = 0;
  long evaluations = 0;
  // The mapping's and the dynamics' posteriors; the candidates of the starts are the
  // mapping's inducing inputs.
  infer::ModelPosterior posterior;
};

TrainedGplvm::TrainedGplvm(TrainedGplvm&&) noexcept = default;
TrainedGplvm::~TrainedGplvm() = default;
double TrainedGplvm::train_seconds() const { return s_->train_seconds; }
long TrainedGplvm::evaluations() const { return s_->evaluations; }

TrainedGplvm::TrainedGplvm(const data::MissingDataProtocol& p, const GplvmOptions& o) : s_(std::make_unique<State>()) {
  if (!o.authors && !o.per_frame && !o.sequence)
    throw Error("gplvm: no reconstruction procedure asked for (authors, per-frame and/or sequence)");
  s_->options = o;
  s_->normalisation = p.normalisation;
  const data::Sequences train = p.training.concatenate();
  const Eigen::MatrixXd Y = p.normalisation.apply(train.Y);
  const std::vector<model::Index> lengths = train.lengths();
  const auto sequences = model::make_sequences(lengths, train.activities);

  model::ModelSpec spec = model::ModelSpec::published_table1(o.latent_dim, o.inducing);
  spec.model.seed = o.seed;
  spec.model.mapping.learn_scales = o.learn_scales;
  if (o.per_activity_inducing) spec.model.inducing_placement = model::InducingPlacement::PerActivity;
  model::Normalisation norm{p.normalisation.bias.transpose(), p.normalisation.scale.transpose()};
  s_->backend = model::make_backend_for_model(o.device);
  s_->model = model::build_model(*s_->backend, spec, Y, norm, sequences);
  if (const auto placed = model::place_on_fastest_device(o.device, s_->backend, s_->model); placed.automatic && o.log)
    *o.log << "  device: " << placed.reason << "\n";
  model::LatentVariableModel& m = *s_->model;

  optimise::TrainOptions to;
  to.lbfgs.max_iterations = o.iterations;
  to.dynamics_fit_iterations = o.dynamics_fit;
  const auto t0 = std::chrono::steady_clock::now();
  const auto progress = [&](const optimise::Progress& pr) {
    if (!o.log || o.progress_every <= 0) return;
    if (pr.iteration % o.progress_every != 0 && pr.iteration != 1 && pr.iteration != o.iterations) return;
    char buf[200];
    std::snprintf(buf, sizeof buf, "  [q=%d M=%d seed=%u] iteration %5ld/%ld  objective %.6g  %.3f s/it  ETA %.0f s\n",
                  o.latent_dim, o.inducing, o.seed, pr.iteration, o.iterations, pr.objective, pr.seconds_per_iteration,
                  pr.eta_seconds);
    *o.log << buf << std::flush;
  };
  const optimise::Summary summary = optimise::train(m, to, progress);
  s_->train_seconds = seconds_since(t0);
  s_->evaluations = summary.iterations;
  if (o.log)
    *o.log << "  trained in " << s_->train_seconds << " s: " << summary.termination << ", objective "
           << summary.final_objective << "\n"
           << model::describe_model(m.to_archive(), "  trained model");

  s_->posterior = infer::model_posterior(m);
  s_->posterior.options.iterations = o.reconstruction_iterations;
  if (o.training_starts) s_->posterior.candidates = m.X();
}

Reconstruction TrainedGplvm::oracle_latent(const data::MissingDataProtocol& p) const {
  const infer::ModelPosterior& post = s_->posterior;
  Reconstruction r;
  r.method = "gplvm";
  r.reconstruction = "oracle-latent";
  r.latent_dim = s_->options.latent_dim;
  r.inducing = s_->options.inducing;
  r.seed = s_->options.seed;
  r.train_seconds = s_->train_seconds;
  const auto t0 = std::chrono::steady_clock::now();
  // The mapping's mean at every training latent point, in raw units.
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  post.mapping->predict(s_->model->X(), mean, var);
  const Eigen::MatrixXd raw = p.normalisation.undo(mean);
  for (const auto& set : p.missing_sets) {
    const std::vector<Index> cols(set.columns.begin(), set.columns.end());
    Eigen::MatrixXd pred(p.missing_rows(), cols.size());
    for (long t = 0; t < p.missing_rows(); ++t) {
      // The training point whose predicted removed columns are nearest their true values.
      double best = INFINITY;
      for (Index n = 0; n < raw.rows(); ++n) {
        double d = 0;
        for (std::size_t j = 0; j < cols.size(); ++j) {
          const double e = raw(n, cols[j]) - p.test.Y(p.missing_from + t, cols[j]);
          d += e * e;
        }
        if (d < best) {
          best = d;
          for (std::size_t j = 0; j < cols.size(); ++j) pred(t, j) = raw(n, cols[j]);
        }
      }
    }
    r.predicted.push_back(pred);
  }
  r.reconstruct_seconds = seconds_since(t0);
  return r;
}

std::vector<Reconstruction> TrainedGplvm::reconstruct(const data::MissingDataProtocol& p) const {
  const GplvmOptions& o = s_->options;
  if (p.normalisation.bias != s_->normalisation.bias || p.normalisation.scale != s_->normalisation.scale)
    throw Error("gplvm: the protocol's normalisation differs from the one the model was trained with");
  const Index T = p.test.Y.rows(), D = p.test.Y.cols();
  const infer::ModelPosterior& post = s_->posterior;
  // --metric-weights: each column's residual weighed as the metric weighs it (in raw units,
  // y / scale), the weights w = (1 / scale) / rms(1 / scale). With the model's learned
  // output scales s (--learn-scales) the mapping's mean and the test rows are scaled by
  // c = s w (infer::observation_model), and the predictions scaled back (take).
  Eigen::RowVectorXd w = Eigen::RowVectorXd::Ones(D);
  if (o.metric_weights) w = p.normalisation.scale.cwiseInverse(), w /= std::sqrt(w.squaredNorm() / D);
  const infer::ObservationModel om = infer::observation_model(post, w);
  const infer::Predictive& mapping = om.mapping;
  const Eigen::MatrixXd Yt = om.to_model(p.normalisation.apply(p.test.Y));
  const bool needs_dynamics = o.authors || o.sequence || o.dynamics_starts;
  if (needs_dynamics && !post.dynamics)
    throw Error("gplvm: the authors' and the sequence reconstruction, and the dynamics' starts, need the model's "
                "dynamics term");
  // Each missing set: its mask, its input (the removed entries are never read; zeroed so that
  // nothing could leak), and the dynamics of the activity that explains the complete frames
  // (those before the gap) best. The evidence does not depend on which columns are missing,
  // so one choice serves every set; validation rehearses each set's own columns.
  struct Set {
    std::vector<Index> cols;
    infer::Observed obs;
    Eigen::MatrixXd Yin;
    std::size_t chosen = 0;
  };
  std::vector<Set> sets;
  for (const auto& ms : p.missing_sets) {
    Set s;
    s.cols.assign(ms.columns.begin(), ms.columns.end());
    s.obs = infer::Observed::missing_columns(T, D, s.cols, p.missing_from);
    s.Yin = s.obs.mask.select(Yt, Eigen::MatrixXd::Zero(T, D));
    if (needs_dynamics) {
      if (!sets.empty() && o.dynamics_choice == infer::DynamicsCriterion::Evidence) {
        s.chosen = sets.front().chosen;
      } else {
        const infer::DynamicsChoice choice = infer::choose_dynamics(
            mapping, post.dynamics->dynamics, s.Yin, s.obs, post.candidates, post.options,
            {o.dynamics_choice, o.dynamics_starts});
        s.chosen = choice.chosen;
        if (o.log) log_choice(*o.log, p, post.dynamics->activities, choice, ms.name);
      }
    }
    sets.push_back(std::move(s));
  }
  // The rows' dynamics: one activity, or each set's in order (leg/body) when they differ.
  const auto chosen_activities = [&] {
    std::string names;
    bool same = true;
    for (const Set& s : sets) {
      same = same && s.chosen == sets.front().chosen;
      names += (names.empty() ? "" : "/") + post.dynamics->activities[s.chosen];
    }
    return same && !sets.empty() ? post.dynamics->activities[sets.front().chosen] : names;
  };

  Reconstruction authors, point, seq;
  for (Reconstruction* r : {&authors, &point, &seq}) {
    r->method = "gplvm";
    r->latent_dim = o.latent_dim;
    r->inducing = o.inducing;
    r->seed = o.seed;
    r->train_seconds = s_->train_seconds;
  }
  // The label says which variants beyond the paper made a row: -s (learned output scales),
  // -x (training starts), -w (the metric's weights), ...; -kK (K per-frame starts) on the
  // per-frame-based rows only.
  const std::string variant = variant_suffix(o);
  const std::string suffix = (o.point_starts > 1 ? "-k" + std::to_string(o.point_starts) : "") + variant;
  authors.reconstruction = infer::to_string(infer::Procedure::Authors) + variant;
  point.reconstruction = infer::to_string(infer::Procedure::PerFrame) + suffix;
  seq.reconstruction = infer::to_string(infer::Procedure::Sequence) + suffix;
  if (o.authors || o.sequence) authors.dynamics = seq.dynamics = chosen_activities();
  if (o.dynamics_starts) point.dynamics = chosen_activities();  // its starts used them
  for (const Set& s : sets) {
    const infer::DynamicsPredictive* dyn = needs_dynamics ? &post.dynamics->dynamics[s.chosen] : nullptr;
    // --dynamics-starts: every procedure's frames start on a path under the chosen dynamics.
    infer::ReconstructionOptions ro = post.options;
    if (o.dynamics_starts) ro.start_dynamics = dyn;
    // The removed part, back to raw units with the training normalisation: y / scale + bias.
    const auto take = [&](const Eigen::MatrixXd& Yhat) {
      const Eigen::MatrixXd Yn = om.from_model(Yhat);
      Eigen::MatrixXd pred(p.missing_rows(), s.cols.size());
      for (long r = 0; r < p.missing_rows(); ++r)
        for (std::size_t j = 0; j < s.cols.size(); ++j)
          pred(r, j) = Yn(p.missing_from + r, s.cols[j]) / p.normalisation.scale(s.cols[j]) +
                       p.normalisation.bias(s.cols[j]);
      return pred;
    };
    if (o.authors) {
      const auto t0 = std::chrono::steady_clock::now();
      const infer::Reconstruction ra = infer::reconstruct_authors(mapping, *dyn, s.Yin, s.obs, post.candidates, ro);
      authors.predicted.push_back(take(ra.Y));
      authors.reconstruct_seconds += seconds_since(t0);
    }
    if (o.per_frame || o.sequence) {
      const auto t0 = std::chrono::steady_clock::now();
      const infer::Reconstruction rp = multistart_points(mapping, s.Yin, s.obs, post.candidates, ro, o.point_starts);
      const double point_seconds = seconds_since(t0);
      point.predicted.push_back(take(rp.Y));
      point.reconstruct_seconds += point_seconds;
      if (o.sequence) {
        const auto t1 = std::chrono::steady_clock::now();
        const infer::Reconstruction rs = infer::reconstruct_sequence(mapping, *dyn, s.Yin, s.obs, rp.X, ro);
        seq.predicted.push_back(take(rs.Y));
        seq.reconstruct_seconds += point_seconds + seconds_since(t1);  // it starts from the per-frame solution
      }
    }
  }
  std::vector<Reconstruction> out;
  if (o.authors) out.push_back(std::move(authors));
  if (o.per_frame) out.push_back(std::move(point));
  if (o.sequence) out.push_back(std::move(seq));
  if (o.oracle_latent) out.push_back(oracle_latent(p));
  return out;
}
std::vector<Reconstruction> gplvm(const data::MissingDataProtocol& p, const GplvmOptions& o) {
  return TrainedGplvm(p, o).reconstruct(p);
}

const char* const kMetricWeightsHelp =
    "every reconstruction weighs each present column's residual in raw units, as the metric and nearest neighbour "
    "do, not in the model's normalised units (beyond the paper; rows labelled authors-w, per-frame-w, sequence-w)";
const char* const kDynamicsStartsHelp =
    "every reconstruction starts its frames at the inducing points chosen for the whole test sequence at once under "
    "the chosen dynamics (Viterbi), not each frame at its own best, so that no start jumps across the latent space "
    "(beyond the paper; rows labelled authors-d, per-frame-d, sequence-d)";
const char* const kPerActivityInducingHelp =
    "the mapping's inducing points are split equally over the activities and evenly spaced within each, not evenly "
    "spaced over all frames, so that the runs get as many as the walks (beyond the paper; rows labelled authors-a, "
    "per-frame-a, sequence-a)";
const char* const kDynamicsChoiceHelp =
    "how the dynamics of a test trial are chosen: evidence (the Laplace evidence of its complete frames under each "
    "activity's dynamics) | validation (the removed columns rehearsed on the last complete frames, the dynamics "
    "whose reconstruction of them is nearest chosen, for each missing set; beyond the paper; rows labelled "
    "authors-v, per-frame-v, sequence-v)";
const char* const kLearnScalesHelp =
    "the mapping learns one scale per output column (after GPmat's learnScales), and every reconstruction weighs "
    "the columns by them (beyond the paper; rows labelled authors-s, per-frame-s, sequence-s)";

std::string variant_suffix(const GplvmOptions& o) {
  return std::string(o.learn_scales ? "-s" : "") + (o.per_activity_inducing ? "-a" : "") +
         (o.training_starts ? "-x" : "") + (o.metric_weights ? "-w" : "") + (o.dynamics_starts ? "-d" : "") +
         (o.dynamics_choice == infer::DynamicsCriterion::Validation ? "-v" : "");
}

}  // namespace tclvm::experiments
