#pragma once
// Simulation from the learned dynamics (section 6.4, Figs. 4-5): the activities' dynamics
// combined as a mixture whose weights change over time, started from one latent point,
// so that e.g. a run turns into a walk; poses are the mapping's posterior mean.
#include <Eigen/Dense>
#include <vector>

#include "infer/reconstruct.h"

namespace tclvm::infer {

// Weights (steps x activities, rows summing to 1) that hold activity `from` until step
// `start`, ramp linearly over `length` steps until `to` has weight `to_weight` (1: a full
// transition; less: a blend of the two, e.g. a slower run), and hold that after.
Eigen::MatrixXd transition_schedule(Index steps, Index activities, Index from, Index to, Index start,
                                    Index length, double to_weight = 1.0);

struct SimulationOptions {
  bool sample = false;  // draw from the mixture's predictive (true) or follow its mean
  unsigned seed = 1;
};

// x[0] = x0; x[t+1] = (x[t] if difference) + sum_a w_ta mean_a(x[t]) (+ noise when sampling,
// variance sum_a w_ta (var_a(x[t]) + noise_a)). Returns (steps + 1) x q.
Eigen::MatrixXd simulate_latent(const std::vector<DynamicsPredictive>& activities, const Eigen::RowVectorXd& x0,
                                const Eigen::MatrixXd& weights, const SimulationOptions& options = {});

}  // namespace tclvm::infer
