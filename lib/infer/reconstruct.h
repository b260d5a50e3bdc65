#pragma once
// Missing-data reconstruction (section 7, Table 1): some columns of some frames of a test
// sequence are missing; find latent points that explain the present columns and predict
// the missing ones by the posterior mean.
//
// Two procedures:
//  - point (the authors'): each incomplete frame on its own. Its latent point starts at the
//    candidate (the inducing inputs) whose predictive likelihood of the present columns is
//    highest and is optimised for that likelihood;
//  - sequence (beyond the paper): the latent trajectory of the whole test sequence,
//    complete frames included, is optimised jointly under the learned dynamics, so that
//    neighbouring frames inform each other; it starts from the point solution.
#include <Eigen/Dense>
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

struct ReconstructionOptions {
  long iterations = 200;          // L-BFGS evaluations per frame (point) or in all (sequence)
  double noise_variance = 1e-3;   // 1/beta of the trained mapping
  // The model's Gaussian prior on latent points, N(0, v I) (0: none). Without it a point
  // far from the data, where the mean reverts to zero and the variance is the kernel's
  // own, can out-score a poorly fitting start, and the optimiser runs off to it.
  double latent_prior_variance = 1.0;
};

struct Reconstruction {
  Eigen::MatrixXd X;      // T x q latent trajectory
  Eigen::MatrixXd Y;      // T x D: present entries as given, missing ones predicted
  double objective = 0;   // final value of the procedure's objective
};

// The authors' procedure. Complete frames get the best candidate, optimised on all columns.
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

// Joint optimisation of the whole trajectory from `start` (the point solution).
Reconstruction reconstruct_sequence(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                    const Eigen::MatrixXd& Y, const Observed& observed,
                                    const Eigen::MatrixXd& start, const ReconstructionOptions& options);

}  // namespace tclvm::infer
