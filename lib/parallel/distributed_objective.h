#pragma once
// The objective of a model trained across MPI ranks, as rank 0's optimiser sees it: one
// evaluation broadcasts theta (the shared parameters and every latent point), every rank
// evaluates its share (rank_objective.h), and the parts of the value and gradient are
// summed onto rank 0. The other ranks wait in serve() for rank 0's next evaluation.
//
// Back-constraints are evaluated on rank 0 (map_back_constraints): it maps X = g(F; A)
// in its whole model, the ranks evaluate that X as any other, and rank 0 takes their
// gradient back through the mappings. That costs rank 0 one mapping and its gradient per
// evaluation, as in one process (O(N D H) for the MLP; the kernel one keeps its N x N
// matrix there), and the ranks nothing.
//
// Failures: a numerical failure on any rank (a Lambda <= 0, a failed Cholesky) becomes a
// NumericalError on rank 0 naming the rank and its message, so that the line search
// backtracks as in one process; the ranks stay in step. Any other error ends the job
// (MpiWorld::abort) rather than leave a rank waiting.
#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "model/fixed_parameters.h"
#include "model/latent_variable_model.h"

#include "parallel/mpi_world.h"
#include "parallel/rank_objective.h"

namespace tclvm::parallel {

class DistributedObjective {
 public:
  // num_params: of the full vector, fixed parameters included (what the ranks evaluate).
  DistributedObjective(const MpiWorld& world, RankObjective& share, Eigen::Index num_params);

  // Rank 0, for a back-constrained model (before hold_fixed): evaluate() then takes and
  // returns the model's packed vector (back-constraint parameters in place of the
  // constrained columns of X); each evaluation sets it in `model`, whose
  // latent_layout() the ranks evaluate, and packed_gradient() takes the gradient back.
  void map_back_constraints(model::LatentVariableModel& model);
  // Rank 0, for a model with fixed parameters (--fix): evaluate() then takes and returns
  // only the free entries, as LatentVariableModel::objective does, and the fixed ones
  // keep their values in `full` (the model's full_params(): they never change).
  void hold_fixed(const model::FixedParameters& fixed, Eigen::VectorXd full);

  // Rank 0 only: the whole objective at theta, its gradient in grad when non-null.
  double evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  // The other ranks: take part in every evaluation until rank 0 calls finish().
  void serve();
  // Rank 0 only: lets serve() return on the other ranks.
  void finish();
  long evaluations() const { return evaluations_; }

  // Where this rank's time went over every evaluation so far: its share (wall and CPU
  // seconds) and the broadcasts and sums, which include waiting for the slowest rank.
  struct Timing {
    long evaluations = 0;
    double share_wall = 0, share_cpu = 0, communication_wall = 0;
  };
  const Timing& timing() const { return timing_; }
  // Collective (after finish() / serve()): every rank's timing on rank 0, in rank order.
  std::vector<Timing> gather_timings() const;

 private:
  enum Command : std::int64_t { kFinish = 0, kValue = 1, kValueAndGradient = 2 };
  // Every rank: its share at theta_, then the sums onto rank 0; returns the summed value
  // (on rank 0) and throws there when a rank failed.
  double evaluate_share(bool with_gradient);
  const MpiWorld& world_;
  RankObjective& share_;
  // The ranks' layout: X and the terms' parameters, fixed ones included.
  Eigen::VectorXd theta_, grad_;
  std::optional<model::FixedParameters> fixed_;  // rank 0, with fixed parameters
  model::LatentVariableModel* model_ = nullptr;  // rank 0, with back-constraints
  Eigen::VectorXd packed_;                       // rank 0, with back-constraints: the model's full vector
  // Rank 0: the full vector the optimiser's entries and the fixed ones make.
  Eigen::VectorXd& full() { return model_ ? packed_ : theta_; }
  long evaluations_ = 0;
  Timing timing_;
};

}  // namespace tclvm::parallel
