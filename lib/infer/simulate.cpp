#include "infer/simulate.h"

#include <cmath>
#include <random>

#include "util/error.h"

namespace tclvm::infer {

Eigen::MatrixXd transition_schedule(Index steps, Index activities, Index from, Index to, Index start, Index length,
                                    double to_weight) {
  if (!(to_weight >= 0 && to_weight <= 1))
    throw Error("transition schedule: the weight of the activity transitioned to is " + std::to_string(to_weight) +
                ", need [0, 1]");
  if (steps < 1 || activities < 1 || from < 0 || from >= activities || to < 0 || to >= activities || start < 0 ||
      length < 0)
    throw Error("transition schedule: steps " + std::to_string(steps) + ", activities " + std::to_string(activities) +
                ", from " + std::to_string(from) + ", to " + std::to_string(to) + ", start " + std::to_string(start) +
                ", length " + std::to_string(length) + ": need steps >= 1 and activities in [0, " +
                std::to_string(activities) + ")");
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(steps, activities);
  for (Index t = 0; t < steps; ++t) {
    const double a = to_weight * (length == 0 ? (t >= start ? 1.0 : 0.0)
                                              : std::clamp(double(t - start) / double(length), 0.0, 1.0));
    w(t, from) += 1 - a;
    w(t, to) += a;
  }
  return w;
}

Eigen::MatrixXd simulate_latent(const std::vector<DynamicsPredictive>& acts, const Eigen::RowVectorXd& x0,
                                const Eigen::MatrixXd& weights, const SimulationOptions& options) {
  const Index A = static_cast<Index>(acts.size()), q = x0.size();
  if (A == 0 || weights.cols() != A)
    throw Error("simulation: " + std::to_string(A) + " activities but weights have " + std::to_string(weights.cols()) +
                " columns");
  for (Index t = 0; t < weights.rows(); ++t)
    if (std::abs(weights.row(t).sum() - 1) > 1e-9 || (weights.row(t).array() < 0).any())
      throw Error("simulation: weights of step " + std::to_string(t) + " are not a distribution");
  for (const auto& a : acts)
    if (!a.dynamics || a.dynamics->latent_dim() != q || a.dynamics->output_dim() != q)
      throw Error("simulation: every activity needs a dynamics model from and to " + std::to_string(q) + " dimensions");
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal(0, 1);
  Eigen::MatrixXd X(weights.rows() + 1, q);
  X.row(0) = x0;
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  for (Index t = 0; t < weights.rows(); ++t) {
    Eigen::RowVectorXd next = Eigen::RowVectorXd::Zero(q);
    double v = 0;
    for (Index a = 0; a < A; ++a) {
      if (weights(t, a) == 0) continue;
      acts[a].dynamics->predict(X.row(t), mean, var);
      Eigen::RowVectorXd step = mean.row(0);
      if (acts[a].difference) step += X.row(t);
      next += weights(t, a) * step;
      v += weights(t, a) * std::max(0.0, var[0] + acts[a].noise_variance);
    }
    if (options.sample)
      for (Index d = 0; d < q; ++d) next[d] += std::sqrt(v) * normal(rng);
    X.row(t + 1) = next;
  }
  return X;
}

}  // namespace tclvm::infer
