#include "train_ranks.h"

#include <cstdio>
#include <cstdlib>

#include "util/error.h"

#ifdef TCLVM_HAVE_MPI
#include "parallel/model_split.h"
#include "parallel/partition.h"
#include "parallel/rank_normalisation.h"
#include "priors/gpdm_prior.h"
#endif

namespace tclvm::cli {

bool launched_with_several_ranks() {
  // Open MPI's mpirun, MPICH/Hydra's mpiexec and Slurm's srun each name the job size.
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"})
    if (const char* v = std::getenv(var)) return std::atoi(v) > 1;
  return false;
}

#ifdef TCLVM_HAVE_MPI

struct TrainRanks::State {
  parallel::MpiWorld world{nullptr, nullptr};
  std::vector<std::int64_t> trial_blocks;   // empty: split rows evenly (a resumed model)
  std::vector<std::int64_t> trial_lengths;  // rank 0: of the gathered trials
  parallel::ModelSplit split;
};

TrainRanks::TrainRanks() : s_(std::make_unique<State>()) {}
TrainRanks::~TrainRanks() = default;
bool TrainRanks::root() const { return s_->world.root(); }
int TrainRanks::size() const { return s_->world.size(); }
void TrainRanks::abort(const std::string& message) const { s_->world.abort(message); }

std::pair<int, int> TrainRanks::my_trials(const std::vector<double>& weights) {
  s_->trial_blocks = parallel::contiguous_blocks(weights, size());
  const int r = s_->world.rank();
  return {static_cast<int>(s_->trial_blocks[r]), static_cast<int>(s_->trial_blocks[r + 1])};
}

data::Normalisation TrainRanks::normalise(data::Dataset& mine) {
  const data::Normalisation norm = parallel::fit_normalisation(s_->world, mine.concatenate().Y);
  for (data::Trial& t : mine.trials) t.Y = norm.apply(t.Y);
  return norm;
}

data::Dataset TrainRanks::gather(data::Dataset mine) {
  const parallel::MpiWorld& w = s_->world;
  std::vector<std::string> names, activities;
  Eigen::MatrixXd lengths(static_cast<Eigen::Index>(mine.trials.size()), 1);
  for (std::size_t i = 0; i < mine.trials.size(); ++i) {
    names.push_back(mine.trials[i].name);
    activities.push_back(mine.trials[i].activity);
    lengths(static_cast<Eigen::Index>(i), 0) = static_cast<double>(mine.trials[i].frame_count());
  }
  const Eigen::MatrixXd Y = w.gather_rows(mine.concatenate().Y);
  const Eigen::MatrixXd all_lengths = w.gather_rows(lengths);
  const auto all_names = w.gather_strings(names), all_activities = w.gather_strings(activities);
  if (!root()) return mine;
  data::Dataset all;
  Eigen::Index row = 0;
  for (Eigen::Index i = 0; i < all_lengths.rows(); ++i) {
    data::Trial t;
    t.name = all_names.at(i);
    t.activity = all_activities.at(i);
    const auto n = static_cast<Eigen::Index>(all_lengths(i, 0));
    t.Y = Y.middleRows(row, n);
    row += n;
    s_->trial_lengths.push_back(n);
    all.trials.push_back(std::move(t));
  }
  return all;
}

void TrainRanks::attach(compute::Backend& backend, model::LatentVariableModel* m) {
  std::vector<std::int64_t> row_starts;
  if (root()) {
    // Each rank keeps the rows of the trials it read; a resumed model's rows split evenly,
    // by whole sequences when it has dynamics.
    std::vector<std::int64_t> lengths(static_cast<std::size_t>(m->Y().rows()), 1);
    if (const auto* dynamics = m->find_term<model::GpdmPrior>()) {
      lengths.clear();
      for (const auto& q : dynamics->sequences()) lengths.push_back(q.length);
    }
    const std::vector<double> weights(lengths.begin(), lengths.end());
    row_starts = !s_->trial_blocks.empty()
                     ? parallel::block_row_starts(s_->trial_lengths, s_->trial_blocks)
                     : parallel::block_row_starts(lengths, parallel::contiguous_blocks(weights, size()));
  }
  s_->split = parallel::split_model(s_->world, backend, m, std::move(row_starts));
}

std::vector<long> TrainRanks::rows_per_rank() const {
  std::vector<long> n;
  for (std::size_t r = 0; r + 1 < s_->split.row_starts.size(); ++r) n.push_back(static_cast<long>(s_->split.row_starts[r + 1] - s_->split.row_starts[r]));
  return n;
}
double TrainRanks::objective(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  return s_->split.objective->evaluate(theta, grad);
}
void TrainRanks::serve() { s_->split.objective->serve(); }
void TrainRanks::finish() { s_->split.objective->finish(); }
void TrainRanks::report_timing() {
  const auto t = s_->split.objective->gather_timings();
  for (std::size_t r = 0; r < t.size(); ++r)
    std::printf("MPI rank %zu: %ld evaluations of %ld rows, %.2f s in its share (%.2f s CPU), %.2f s in broadcasts "
                "and sums (waiting for the slowest rank included)\n",
                r, t[r].evaluations, static_cast<long>(s_->split.row_starts[r + 1] - s_->split.row_starts[r]),
                t[r].share_wall, t[r].share_cpu, t[r].communication_wall);
}
void TrainRanks::record_jitters(model::LatentVariableModel& m) const { s_->split.share->record_jitters(m); }
bool TrainRanks::jitter_grew() const { return s_->split.share->jitter_grew(); }

#else  // built without MPI: there are no ranks to train on

struct TrainRanks::State {};
[[noreturn]] static void no_mpi() {
  throw Error("this tclvm was built without MPI (TCLVM_MPI off, or no MPI found by CMake), so it cannot train "
              "across mpirun's ranks: install libopenmpi-dev (scripts/deps.sh) and rebuild, or run tclvm train "
              "without mpirun");
}
TrainRanks::TrainRanks() { no_mpi(); }
TrainRanks::~TrainRanks() = default;
bool TrainRanks::root() const { no_mpi(); }
int TrainRanks::size() const { no_mpi(); }
void TrainRanks::abort(const std::string&) const { no_mpi(); }
std::pair<int, int> TrainRanks::my_trials(const std::vector<double>&) { no_mpi(); }
data::Normalisation TrainRanks::normalise(data::Dataset&) { no_mpi(); }
data::Dataset TrainRanks::gather(data::Dataset) { no_mpi(); }
void TrainRanks::attach(compute::Backend&, model::LatentVariableModel*) { no_mpi(); }
std::vector<long> TrainRanks::rows_per_rank() const { no_mpi(); }
double TrainRanks::objective(const Eigen::VectorXd&, Eigen::VectorXd*) { no_mpi(); }
void TrainRanks::serve() { no_mpi(); }
void TrainRanks::finish() { no_mpi(); }
void TrainRanks::report_timing() { no_mpi(); }
void TrainRanks::record_jitters(model::LatentVariableModel&) const { no_mpi(); }
bool TrainRanks::jitter_grew() const { no_mpi(); }

#endif

}  // namespace tclvm::cli
