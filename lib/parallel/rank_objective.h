#pragma once
// One rank's share of a GP-LVM's objective (eq. 2 with FITC, section 4), for training
// split by rows across MPI ranks. Rank 0 holds the whole model and the packed parameter
// vector theta the optimiser moves; every rank holds the normalised poses of its own
// rows [row_begin, row_begin + n) and evaluates, at the same theta,
//   its rows' part of -log p(Y | X, Z, theta, beta) (the FITC statistics summed over the
//   ranks by the RowShare), its rows' part of the Gaussian prior on X,
//   its sequences' part of the GPDM dynamics prior when the model has one (rank_dynamics.h),
// with one rank adding the terms that belong to no row (log|A|, the K_uu gradient, the
// eq. 5 hyperprior). The parts of value and gradient sum over ranks to the one-process
// LatentVariableModel::objective, theta in that model's latent layout (latent_layout(): the
// packed vector itself without back-constraints):
//   [ X (N x q, column-major) | Z (M x q, free inducing inputs only) | kernel log-params | log beta
//     | the dynamics' parameters ].
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "likelihood/row_share.h"
#include "priors/gaussian_prior.h"
#include "model/gp_mapping.h"
#include "model/latent_variable_model.h"
#include "parallel/rank_dynamics.h"

namespace tclvm::parallel {

using Eigen::Index;

// What every rank needs to know of rank 0's model to evaluate its share.
struct ModelShape {
  std::int64_t N = 0, q = 0, M = 0, num_params = 0;  // num_params: of the latent layout, fixed ones included
  std::int64_t mapping_params = 0;  // Z when free, kernel log-params, log beta: after X in theta
  std::vector<std::int64_t> tied;  // frames Z is tied to; empty: free Z
  std::string kernel;
  bool hyperprior = true;
  double x_prior_variance = 0;     // 0: no prior on X
  double jitter = 0;               // of K_uu, as the model file records it
  std::optional<DynamicsShape> dynamics;

  // The shape of a model that training split by rows supports: a FITC mapping, the
  // Gaussian prior on X or FITC GPDM dynamics (sequences stay whole on one rank), no
  // exact dynamics GP or LLE prior (their terms link rows across the split). Fixed
  // parameters (--fix) are supported: the ranks evaluate the full vector, and rank 0 packs
  // the free entries (DistributedObjective::hold_fixed). So are back-constraints: the ranks
  // see X, which rank 0 maps (DistributedObjective::map_back_constraints), so num_params
  // counts the model's latent layout, not its packed vector. Throws naming what the model
  // has that it does not support.
  static ModelShape of(model::LatentVariableModel& model);
};

class RankObjective {
 public:
  // Y: this rank's normalised rows, starting at row_begin of the whole data set; share:
  // the mapping's; dynamics_shares: each dynamics GP's (needed when the shape has dynamics).
  RankObjective(compute::Backend& backend, const ModelShape& shape, const Eigen::MatrixXd& Y,
                Index row_begin, likelihood::RowShare& share, const RowShareFactory& dynamics_shares = {});

  // This rank's part of the value; grad (resized to theta's size) gets this rank's part
  // of the gradient: its rows of dL/dX, its part of the shared parameters' gradient.
  double evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);

  // The K_uu jitters after the last evaluation (identical on every rank) into rank 0's
  // model, the mapping's and each dynamics GP's, so that a checkpoint records them; and
  // whether any grew.
  void record_jitters(model::LatentVariableModel& root_model);
  bool jitter_grew();
  Index rows() const { return n_; }

 private:
  ModelShape shape_;
  Index row_begin_, n_;
  std::unique_ptr<model::GpMapping> mapping_;
  std::unique_ptr<model::GaussianPrior> prior_;
  std::unique_ptr<RankDynamics> dynamics_;
  Eigen::MatrixXd X_, dX_, Z_;
  Eigen::VectorXd mapping_params_, dmapping_;
};

}  // namespace tclvm::parallel
