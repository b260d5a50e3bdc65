#pragma once
// Starts that follow the dynamics (beyond the paper): every frame of a test sequence starts
// at a candidate (an inducing input, or a training latent point), as in the protocol, but
// the candidates are chosen for the whole sequence at once instead of frame by frame.
//
// Why: chosen alone, a frame whose present columns are ambiguous (the upper body removed
// from a run leaves the legs, which a walk's or another run's phase fits about as well) can
// start at the far side of the latent space from its neighbours. Under a run's dynamics,
// whose noise is small, one such jump costs ~1e7 in the dynamics' likelihood, and the joint
// optimisation, pulling the path together, drags it off the data, where the mean reverts to
// the prior's and every removed value is predicted as the training mean (CMU 35_22, upper
// body: 14.2 deg against nearest neighbour's 7.8).
#include <Eigen/Dense>

#include "infer/predictive.h"
#include "infer/reconstruct.h"

namespace tclvm::infer {

// The path of candidates c_0 .. c_{T-1} (T x q, one candidate row per frame) that minimises
//   sum_t score_t(c_t) + sum_t step(c_t -> c_{t+1}),
// score_t as candidate_scores ranks frame t's present columns (with the latent prior when
// latent_prior_variance > 0), step the dynamics' -log p(x_{t+1} = c_{t+1} | x_t = c_t)
// (dynamics_negative_log_likelihood's one-step term), by Viterbi's dynamic programme:
// O(T C^2) for C candidates. Ties go to the earlier candidate.
Eigen::MatrixXd dynamics_candidates(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                    double noise_variance, const Eigen::MatrixXd& Y, const Observed& observed,
                                    const Eigen::MatrixXd& candidates, double latent_prior_variance);

}  // namespace tclvm::infer
