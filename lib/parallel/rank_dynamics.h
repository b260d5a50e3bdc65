#pragma once
// One rank's share of the GPDM dynamics prior (priors/gpdm_prior.h, eq. 3) for training
// split by rows across MPI ranks. Sequences never split across ranks, so every (x[t],
// x[t+1]) pair and every sequence's first point belong to one rank: each rank evaluates
// the start-point terms of its own sequences and, per activity, the FITC statistics of its
// own pairs, which the RowShare sums before the M x M algebra (as the pose mapping's rows,
// likelihood/row_share.h); the terms that belong to no pair (log|A|, the K_uu gradient,
// the eq. 5 hyperprior) are added by one rank. An activity's inducing inputs are tied to
// latent points of any rank (Z = X[rows], read from theta, which every rank holds whole)
// or free; their gradient reaches theta from every rank, and the parts add up.
// Only FITC dynamics splits this way: the exact dynamics GP's N x N covariance links the
// pairs of different ranks (DynamicsShape::of refuses it).
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "covariance/covariance.h"
#include "likelihood/row_share.h"
#include "model/gp_mapping.h"
#include "model/latent_variable_model.h"
#include "priors/gpdm_prior.h"

namespace tclvm::parallel {

using Eigen::Index;

// What every rank needs to know of rank 0's dynamics prior.
struct DynamicsShape {
  std::int64_t offset = 0;         // of the prior's parameters in the full theta
  bool difference = true;
  double start_variance = 1;
  std::string kernel;
  bool hyperprior = true;
  std::vector<model::Sequence> sequences;  // every rank's, in row order
  struct Activity {
    std::string name;
    std::vector<std::int64_t> inducing_rows;  // rows of X that Z is tied to; empty: free Z
    std::int64_t M = 0;
    // The dynamics GP's parameters as rank 0 holds them ([Z (free only) | kernel log-params |
    // log beta]); the prior optimises the first num_free (gpdm_prior.h holds out beta, and
    // the kernel's under --fixed-dynamics: always a tail), the rest keep these values.
    Eigen::VectorXd params;
    std::int64_t num_free = 0;
    double jitter = 0;
    // The rank that adds the terms that belong to no pair: the first that holds pairs of
    // this activity (set by the split, which knows every rank's rows).
    std::int64_t shared_terms_rank = 0;
  };
  std::vector<Activity> activities;

  // The shape of the model's GpdmPrior, whose parameters start at `offset` in theta.
  // Throws for the exact dynamics GP (--dynamics gp).
  static DynamicsShape of(model::GpdmPrior& prior, std::int64_t offset);
};

// The RowShare of one activity's GP, whose shared terms the given rank adds.
using RowShareFactory = std::function<std::unique_ptr<likelihood::RowShare>(std::int64_t shared_terms_rank)>;

class RankDynamics {
 public:
  // This rank holds rows [row_begin, row_begin + rows) of X; every sequence of the shape
  // lies inside one rank's rows (throws naming the sequence otherwise).
  // N x q: the whole X's shape.
  RankDynamics(compute::Backend& backend, const DynamicsShape& shape, Index N, Index q, Index row_begin, Index rows,
               const RowShareFactory& shares);

  // This rank's part of the prior at theta (laid out as the model lays it out; X, N x q, at
  // its head). X: this rank's rows of it. With grad: its rows' dL/dX accumulated into dX
  // (rows x q), and its part of the inducing rows' and the prior's parameters' gradient
  // added into grad (the full vector).
  double evaluate(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, Eigen::MatrixXd* dX, Eigen::VectorXd* grad);

  // After an evaluation: the K_uu jitter of each activity's GP (identical on every rank),
  // in the shape's order, and whether any grew.
  std::vector<double> jitters();
  bool jitter_grew();

 private:
  struct Activity {
    std::size_t k;                               // its entry in shape_.activities
    std::unique_ptr<likelihood::RowShare> share;
    std::vector<std::pair<Index, Index>> pairs;  // this rank's, in its own row numbers
    std::unique_ptr<model::GpMapping> gp;        // over those pairs, with free Z
    // Without pairs here: the kernel and Z to take part in the GP's sums with (gp null).
    std::unique_ptr<covariance::Covariance> kernel;
    compute::DeviceMatrix Zd;
    double jitter = 0;
    bool jitter_grew = false;
    Eigen::VectorXd params, dparams;             // the GP's: [Z | kernel log-params | log beta]
    Eigen::MatrixXd Xin, Xout, dXin;
  };
  compute::Backend& backend_;
  DynamicsShape shape_;
  Index N_, q_, row_begin_;
  std::vector<model::Sequence> sequences_;  // this rank's, in its own row numbers
  std::vector<Activity> activities_;
};

}  // namespace tclvm::parallel
