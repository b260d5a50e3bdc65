#pragma once
// `mpirun -np P tclvm train ...` (README "Many machines (MPI)"): what tclvm train does
// differently on P ranks. Every rank reads only its own trials (a contiguous block of
// about equal size) and normalises them with the statistics summed over the ranks; rank 0
// gathers the normalised trials, builds (or resumes) the model as one process would, drives
// L-BFGS, prints and writes the checkpoints and the model; every
// rank evaluates its rows' share of each objective (lib/parallel). A resumed model's
// rows are split evenly, so a run resumes with any P.
// In a build without MPI (TCLVM_MPI off) the constructor throws, saying so.
#include <Eigen/Dense>
#include <memory>
#include <utility>
#include <vector>

#include "compute/backend.h"
#include "data/dataset.h"
#include "data/normalisation.h"
#include "model/latent_variable_model.h"

namespace tclvm::cli {

// Whether mpirun / mpiexec / srun started this process as one of several ranks (their
// environment variables); a plain `tclvm train` never initialises MPI.
bool launched_with_several_ranks();

class TrainRanks {
 public:
  TrainRanks();  // MPI_Init
  ~TrainRanks();
  bool root() const;
  int size() const;
  // Ends every rank with this message: after an error on one rank the others could
  // wait forever for it in a collective.
  [[noreturn]] void abort(const std::string& message) const;

  // Of the trials with these weights (file bytes, or frames), the ones this rank reads:
  // [first, last). Remembered, so that each rank's rows are then its own trials' rows.
  std::pair<int, int> my_trials(const std::vector<double>& weights);
  // Collective: the normalisation of every rank's trials (parallel::fit_normalisation,
  // from each rank's own statistics), applied to this rank's trials in place.
  data::Normalisation normalise(data::Dataset& mine);
  // Rank 0: every rank's trials in trial order (the one-process data set); the others:
  // their own, unchanged.
  data::Dataset gather(data::Dataset mine);

  // Every rank: splits the rows of rank 0's model (null on the others) across the ranks
  // and sets up each rank's share of the objective on its backend.
  void attach(compute::Backend& backend, model::LatentVariableModel* root_model);
  // Rank 0, after attach(): how many rows each rank evaluates.
  std::vector<long> rows_per_rank() const;
  // Rank 0: the objective (value, gradient) summed over the ranks.
  double objective(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  // The other ranks: evaluate until rank 0 calls finish().
  void serve();
  void finish();
  // Collective, after finish() / serve(): rank 0 prints where each rank's time went.
  void report_timing();
  // The K_uu jitters the shares use (identical on every rank: the mapping's and each
  // dynamics GP's) into rank 0's model, and whether any grew.
  void record_jitters(model::LatentVariableModel& root_model) const;
  bool jitter_grew() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace tclvm::cli
