#include "infer/dynamics_starts.h"

#include <string>
#include <vector>

#include "util/error.h"

namespace tclvm::infer {

Eigen::MatrixXd dynamics_candidates(const Predictive& mapping, const DynamicsPredictive& dyn, double noise_variance,
                                    const Eigen::MatrixXd& Y, const Observed& observed,
                                    const Eigen::MatrixXd& candidates, double latent_prior_variance) {
  if (!dyn.dynamics) throw Error("dynamics starts: no dynamics model given");
  const Index T = Y.rows(), C = candidates.rows(), q = candidates.cols();
  if (observed.rows() != T || observed.mask.cols() != Y.cols())
    throw Error("dynamics starts: the mask is " + std::to_string(observed.rows()) + "x" +
                std::to_string(observed.mask.cols()) + ", Y " + std::to_string(T) + "x" + std::to_string(Y.cols()));
  if (C < 1 || dyn.dynamics->latent_dim() != q || dyn.dynamics->output_dim() != q)
    throw Error("dynamics starts: " + std::to_string(C) + " candidates of " + std::to_string(q) +
                " dimensions, dynamics from " + std::to_string(dyn.dynamics->latent_dim()) + " to " +
                std::to_string(dyn.dynamics->output_dim()));
  if (T == 0) return Eigen::MatrixXd(0, q);

  // step(c, d) = -log p(x_{t+1} = candidate d | x_t = candidate c), from one prediction at
  // every candidate.
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  dyn.dynamics->predict(candidates, mean, var);
  floor_variance(var);
  Eigen::MatrixXd step(C, C);
  for (Index c = 0; c < C; ++c) {
    const double s = var[c] + dyn.noise_variance;
    if (!(s > 0)) throw NumericalError("dynamics starts: predictive variance <= 0 at candidate " + std::to_string(c));
    for (Index d = 0; d < C; ++d) {
      const double r2 = dyn.difference ? ((candidates.row(d) - candidates.row(c)) - mean.row(c)).squaredNorm()
                                       : (candidates.row(d) - mean.row(c)).squaredNorm();
      step(c, d) = isotropic_negative_log_likelihood(r2, s, static_cast<double>(q));
    }
  }

  // Viterbi: cost(d) = the least cost of a path over frames 0..t ending at candidate d;
  // from(d, t) = the candidate of frame t - 1 on that path.
  const Eigen::MatrixXd scores =
      candidate_score_table(mapping, noise_variance, Y, observed, candidates, latent_prior_variance);
  Eigen::VectorXd cost = scores.col(0);
  Eigen::Matrix<Index, Eigen::Dynamic, Eigen::Dynamic> from(C, T);
  for (Index t = 1; t < T; ++t) {
    const auto here = scores.col(t);
    Eigen::VectorXd next(C);
    for (Index d = 0; d < C; ++d) {
      Index best = 0;
      (cost + step.col(d)).minCoeff(&best);
      from(d, t) = best;
      next[d] = cost[best] + step(best, d) + here[d];
    }
    cost = next;
  }
  Index c = 0;
  cost.minCoeff(&c);
  Eigen::MatrixXd X(T, q);
  for (Index t = T - 1; t >= 0; --t) {
    X.row(t) = candidates.row(c);
    if (t > 0) c = from(c, t);
  }
  return X;
}

}  // namespace tclvm::infer
