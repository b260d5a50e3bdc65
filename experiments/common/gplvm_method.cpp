#include "common/gplvm_method.h"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <ostream>

#include "compute/make_backend.h"
#include "infer/predictive.h"
#include "infer/reconstruct.h"
#include "model/gpdm_prior.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "util/error.h"

namespace tclvm::experiments {

using Eigen::Index;

int published_inducing(int q) { return q == 4 ? 200 : 100; }

namespace {

model::GpdmPrior* dynamics_of(model::LatentVariableModel& m) {
  for (const auto& t : m.terms())
    if (auto* g = dynamic_cast<model::GpdmPrior*>(t.get())) return g;
  return nullptr;
}

}  // namespace

std::vector<Reconstruction> gplvm(const data::MissingDataProtocol& p, const GplvmOptions& o) {
  if (!o.point && !o.sequence) throw Error("gplvm: no reconstruction procedure asked for (point and/or sequence)");
  const data::Sequences train = p.training.concatenate();
  const Eigen::MatrixXd Y = p.normalisation.apply(train.Y);
  std::vector<model::Index> lengths;
  for (int i = 0; i < train.sequence_count(); ++i) lengths.push_back(train.length(i));
  const auto sequences = model::make_sequences(lengths, train.activities);

  model::ModelSpec spec = model::ModelSpec::published_table1(o.latent_dim, o.inducing);
  spec.model.seed = o.seed;
  model::Normalisation norm{p.normalisation.bias.transpose(), p.normalisation.scale.transpose()};
  auto backend = compute::make_backend(o.device);
  auto m = model::build_model(*backend, spec, Y, norm, sequences);

  optimise::TrainOptions to;
  to.lbfgs.max_iterations = o.iterations;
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
  const optimise::Summary summary = optimise::train(*m, to, progress);
  const double train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.log)
    *o.log << "  trained in " << train_seconds << " s: " << summary.termination << ", objective "
           << summary.final_objective << "\n";

  // The mapping's posterior; the predictive variance from Q is of f (its white part
  // included through k(x, x)), the observation noise is 1/beta.
  infer::PredictiveState ms;
  m->mapping().posterior(m->X(), ms.inputs, ms.weights, ms.Q);
  const Eigen::MatrixXd candidates = ms.inputs;
  const infer::Predictive mapping(m->mapping().kernel(), ms);
  infer::ReconstructionOptions ro;
  ro.iterations = o.reconstruction_iterations;
  ro.noise_variance = std::exp(-m->mapping().log_beta());
  ro.latent_prior_variance = m->config().x_prior_variance;

  std::optional<infer::Predictive> dyn_pred;
  infer::DynamicsPredictive dyn;
  if (o.sequence) {
    model::GpdmPrior* g = dynamics_of(*m);
    if (!g) throw Error("gplvm: the sequence reconstruction needs the model's dynamics term");
    const auto acts = g->activities();
    if (std::find(acts.begin(), acts.end(), p.test.activity) == acts.end())
      throw Error("gplvm: the test trial " + p.test.name + " is a '" + p.test.activity +
                  "', an activity without training sequences");
    infer::PredictiveState ds;
    g->posterior(p.test.activity, m->X(), ds.inputs, ds.weights, ds.Q);
    model::GpMapping& dg = g->activity_mapping(p.test.activity);
    dyn_pred.emplace(dg.kernel(), ds);
    dyn.dynamics = &*dyn_pred;
    dyn.noise_variance = std::exp(-dg.log_beta());
    dyn.difference = g->config().difference;
  }

  const Eigen::MatrixXd Yt = p.normalisation.apply(p.test.Y);
  const Index T = Yt.rows(), D = Yt.cols();
  Reconstruction point, seq;
  for (Reconstruction* r : {&point, &seq}) {
    r->method = "gplvm";
    r->latent_dim = o.latent_dim;
    r->inducing = o.inducing;
    r->seed = o.seed;
    r->train_seconds = train_seconds;
  }
  point.reconstruction = "point";
  seq.reconstruction = "sequence";
  for (const auto& set : p.missing_sets) {
    std::vector<Index> cols(set.columns.begin(), set.columns.end());
    const infer::Observed obs = infer::Observed::missing_columns(T, D, cols, p.missing_from);
    // The removed entries are never read; zero them so that nothing could leak.
    const Eigen::MatrixXd Yin = obs.mask.select(Yt, Eigen::MatrixXd::Zero(T, D));
    const auto s0 = std::chrono::steady_clock::now();
    const infer::Reconstruction rp = infer::reconstruct_points(mapping, Yin, obs, candidates, ro);
    const double point_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    const auto take = [&](const Eigen::MatrixXd& Yhat) {
      Eigen::MatrixXd pred(p.missing_rows(), cols.size());
      for (long r = 0; r < p.missing_rows(); ++r)
        for (std::size_t j = 0; j < cols.size(); ++j) pred(r, j) = Yhat(p.missing_from + r, cols[j]);
      // Back to raw units with the training normalisation: y / scale + bias.
      for (std::size_t j = 0; j < cols.size(); ++j)
        pred.col(j) = (pred.col(j).array() / p.normalisation.scale(cols[j]) + p.normalisation.bias(cols[j])).matrix();
      return pred;
    };
    point.predicted.push_back(take(rp.Y));
    point.reconstruct_seconds += point_seconds;
    if (o.sequence) {
      const auto s1 = std::chrono::steady_clock::now();
      const infer::Reconstruction rs = infer::reconstruct_sequence(mapping, dyn, Yin, obs, rp.X, ro);
      seq.predicted.push_back(take(rs.Y));
      seq.reconstruct_seconds += point_seconds +
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - s1).count();
    }
  }
  std::vector<Reconstruction> out;
  if (o.point) out.push_back(std::move(point));
  if (o.sequence) out.push_back(std::move(seq));
  return out;
}

}  // namespace tclvm::experiments
