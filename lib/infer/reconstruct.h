#pragma once
// Missing-data reconstruction (section 7, Table 1): some columns of some frames of a test
// sequence are missing; find latent points that explain the present columns and predict
// the missing ones by the posterior mean.
//
// Three procedures, each starting every frame at the candidate (the inducing inputs) whose
// predictive likelihood of its present columns is highest:
//  - authors (GPmat's fgplvmOptimiseSequence, the published Table 1 procedure): the latent
//    points of the whole test sequence are optimised jointly for the sequence likelihood
//    of sequence_likelihood.h -- the present values under the *joint* T x T posterior
//    covariance of the test points, plus the dynamics' likelihood of the latent sequence
//    with the joint covariance of its steps; no Gaussian latent prior;
//  - per-frame (GPmat's fgplvmOptimisePoint fallback): each frame on its own, for its
//    present columns' likelihood with the per-frame variance;
//  - sequence (a variant): the whole trajectory jointly, from the per-frame solution, for
//    the per-frame likelihoods plus the dynamics' per-step likelihoods -- the authors'
//    objective with every off-diagonal posterior covariance dropped (frames and steps
//    independent given X), and with the latent prior.
// ReconstructionOptions::start_dynamics (dynamics_starts.h, beyond the paper) starts them all
// on the path of candidates chosen for the whole sequence under a dynamics instead.
#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <vector>

#include "infer/predictive.h"

namespace tclvm::infer {

// Which entries of a T x D sequence are observed.
struct Observed {
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> mask;  // T x D, true = present
  // The protocol's pattern: `columns` missing from row `from` (0-based) on.
  static Observed missing_columns(Index T, Index D, const std::vector<Index>& columns, Index from);
  Index rows() const { return mask.rows(); }
  bool complete(Index t) const { return mask.row(t).all(); }
};

// -log N(y_present | mean_present(x), (var(x) + noise) I) summed over the given frames,
// and dL/dX when dX is non-null (rows of frames not in `rows` untouched).
double frame_negative_log_likelihood(const Predictive& mapping, double noise_variance,
                                     const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                                     const Observed& observed, Eigen::MatrixXd* dX);

// -log N(r | 0, s I) of an n-dimensional residual r with squared norm r2: the one place of the
// Gaussian term every frame, candidate and dynamics step is scored by.
inline double isotropic_negative_log_likelihood(double r2, double s, double n) {
  return 0.5 * r2 / s + 0.5 * n * std::log(2 * M_PI * s);
}

// The posterior variance of f is >= 0, but k(x, x) - k(x, U) Q k(U, x) is a difference of
// nearly equal numbers: for a nearly noiseless model (dynamics white variance ~1e-7 under a
// signal variance 1e4 times larger) the computed value can fall below -noise, and the
// likelihood would refuse a valid model. The variance is floored at zero; where the floor
// holds it no longer depends on x, so the returned mask drops its gradient there.
Eigen::Array<bool, Eigen::Dynamic, 1> floor_variance(Eigen::VectorXd& var);

struct DynamicsPredictive;

struct ReconstructionOptions {
  long iterations = 200;          // L-BFGS evaluations per frame (point) or in all (sequence)
  double noise_variance = 1e-3;   // 1/beta of the trained mapping
  // The model's Gaussian prior on latent points, N(0, v I) (0: none). Without it a point
  // far from the data, where the mean reverts to zero and the variance is the kernel's
  // own, can out-score a poorly fitting start, and the optimiser runs off to it.
  double latent_prior_variance = 1.0;
  // Where every procedure's frames start: null, each frame at its own best candidate (the
  // protocol's); else the candidates chosen for the whole sequence at once under these
  // dynamics (dynamics_starts.h; beyond the paper).
  const DynamicsPredictive* start_dynamics = nullptr;
};

struct Reconstruction {
  Eigen::MatrixXd X;      // T x q latent trajectory
  Eigen::MatrixXd Y;      // T x D: present entries as given, missing ones predicted
  Eigen::MatrixXd start;  // T x q where the optimisation started
  double initial_objective = 0;  // the procedure's objective at `start`
  double objective = 0;   // final value of the procedure's objective
};

// -log p(present columns of frame y | x = candidate c) (+ the latent prior when v > 0) for
// every candidate: how each procedure ranks its starts.
Eigen::VectorXd candidate_scores(const Predictive& mapping, double noise_variance, const Eigen::RowVectorXd& y,
                                 const Eigen::Matrix<bool, 1, Eigen::Dynamic>& present,
                                 const Eigen::MatrixXd& candidates, double latent_prior_variance);
// candidate_scores of every frame of Y (C x T: column t for frame t), from one prediction.
Eigen::MatrixXd candidate_score_table(const Predictive& mapping, double noise_variance, const Eigen::MatrixXd& Y,
                                      const Observed& observed, const Eigen::MatrixXd& candidates,
                                      double latent_prior_variance);
// Each frame's best-scoring candidate (T x q).
Eigen::MatrixXd best_candidates(const Predictive& mapping, double noise_variance, const Eigen::MatrixXd& Y,
                                const Observed& observed, const Eigen::MatrixXd& candidates,
                                double latent_prior_variance);

// The per-frame procedure. Complete frames get the best candidate, optimised on all columns.
Reconstruction reconstruct_points(const Predictive& mapping, const Eigen::MatrixXd& Y,
                                  const Observed& observed, const Eigen::MatrixXd& candidates,
                                  const ReconstructionOptions& options);

// The dynamics of one activity for the sequence procedure: x[t+1] (or x[t+1] - x[t] when
// `difference`) ~ N(mean(x[t]), (var(x[t]) + noise) I).
struct DynamicsPredictive {
  const Predictive* dynamics = nullptr;
  double noise_variance = 0;
  bool difference = true;
};

// -log p(x[1..T-1] | x[0]) under the dynamics, and dL/dX.
double dynamics_negative_log_likelihood(const DynamicsPredictive& dyn, const Eigen::MatrixXd& X,
                                        Eigen::MatrixXd* dX);

// The sequence variant: joint optimisation of the whole trajectory from `start` (the
// per-frame solution).
Reconstruction reconstruct_sequence(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                    const Eigen::MatrixXd& Y, const Observed& observed,
                                    const Eigen::MatrixXd& start, const ReconstructionOptions& options);

// The authors' procedure (options.latent_prior_variance is not used: their objective has
// no latent prior; options.iterations are the L-BFGS evaluations of the joint optimisation).
Reconstruction reconstruct_authors(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                   const Eigen::MatrixXd& Y, const Observed& observed,
                                   const Eigen::MatrixXd& candidates, const ReconstructionOptions& options);

// The authors' objective: -log p(Y_present | X) - log p(X | dynamics), joint covariances.
double authors_objective(const Predictive& mapping, const DynamicsPredictive& dynamics, double noise_variance,
                         const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const Observed& observed,
                         Eigen::MatrixXd* dX);

// -log p(Y_present | dynamics) by Laplace's approximation around the optimum X of the
// authors' objective f: f(X) + log|H|/2 - (Tq/2) log 2 pi, H the Hessian of f at X.
double laplace_negative_log_evidence(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                     double noise_variance, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                                     const Observed& observed);

}  // namespace tclvm::infer
