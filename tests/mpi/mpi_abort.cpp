// Run under `mpirun -np P` by tests/mpi/abort.sh: one rank (not 0) fails during an
// evaluation with an error that is not a NumericalError, and the whole job must end
// (DistributedObjective::evaluate_share -> MpiWorld::abort) rather than leave rank 0
// waiting in the statistics' sum for a rank that will never reach it.
//
// The failure is injected here, in test code: every rank evaluates its share of a FITC
// model through the real RankObjective and DistributedObjective, whose row share is
// MpiRowShare wrapped by FailingRowShare below. Once armed, on the failing rank only, the
// wrapper throws a plain tclvm::Error where the likelihood sums its row statistics (what
// a lost OpenCL device or an exhausted buffer would throw there), without taking part in
// the sum. The other ranks are by then inside that sum, so only MPI_Abort can end them.
//
// Before that, one evaluation without the failure must agree with the one-process
// objective, so that the job ends for the injected reason and not a broken setup. Rank 0
// prints what it did; the script checks the exit status, the time and the message.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "compute/make_backend.h"
#include "data/generated.h"
#include "optimise/train_config.h"
#include "parallel/distributed_objective.h"
#include "parallel/partition.h"
#include "synth/gait.h"
#include "util/error.h"

using namespace tclvm;

namespace {
// The message abort.sh looks for in the job's stderr after "error: ".
constexpr const char* kInjected = "injected by mpi_abort: the row statistics could not be read back from the device";

class FailingRowShare final : public likelihood::RowShare {
 public:
  FailingRowShare(const parallel::MpiWorld& world, int failing_rank) : world_(world), inner_(world), failing_rank_(failing_rank) {}
  void arm() { armed_ = true; }
  void sum(double* data, std::size_t n, const std::string& failure) override {
    if (armed_ && world_.rank() == failing_rank_) throw Error(kInjected);  // not a NumericalError
    inner_.sum(data, n, failure);
  }
  bool adds_shared_terms() const override { return inner_.adds_shared_terms(); }

 private:
  const parallel::MpiWorld& world_;
  parallel::MpiRowShare inner_;
  int failing_rank_;
  bool armed_ = false;
};
}  // namespace

int main(int argc, char** argv) {
  int failing_rank = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: mpirun -np P mpi_abort [FAILING_RANK]\n  one evaluation of a FITC model split across the P "
                  "ranks, then one in which rank FAILING_RANK (default 1, not 0) throws a plain error: the job must "
                  "end through MPI_Abort, naming that rank and the error\n");
      return 0;
    }
    failing_rank = std::atoi(argv[i]);
  }
  parallel::MpiWorld world(&argc, &argv);
  try {
    if (failing_rank < 1 || failing_rank >= world.size())
      throw Error("mpi_abort: the failing rank must be one of 1.." + std::to_string(world.size() - 1) + ", got " +
                  std::to_string(failing_rank));
    // Every rank builds the same model from the embedded gait (deterministic), so that
    // each knows its shape and its own rows without split_model, whose row share this
    // test replaces.
    const data::Sequences seqs = data::dataset_from_gait(synth::generate_gait()).concatenate();
    std::vector<Eigen::Index> lengths;
    std::vector<std::int64_t> lengths64;
    std::vector<double> weights;
    for (int i = 0; i < seqs.sequence_count(); ++i) {
      lengths.push_back(seqs.length(i));
      lengths64.push_back(seqs.length(i));
      weights.push_back(static_cast<double>(seqs.length(i)));
    }
    optimise::TrainConfig config;
    config.inducing = 20;
    auto backend = compute::make_backend("cpu");
    auto m = config.build(*backend, seqs.Y, lengths, seqs.activities);
    const parallel::ModelShape shape = parallel::ModelShape::of(*m);
    const auto starts = parallel::block_row_starts(lengths64, parallel::contiguous_blocks(weights, world.size()));
    const std::int64_t begin = starts[world.rank()], rows = starts[world.rank() + 1] - begin;
    FailingRowShare row_share(world, failing_rank);
    parallel::RankObjective share(*backend, shape, m->Y().middleRows(begin, rows), begin, row_share);
    parallel::DistributedObjective objective(world, share, shape.num_params);

    if (!world.root()) {
      objective.serve();  // the evaluation that agrees
      row_share.arm();
      objective.serve();  // the failing rank ends the job in here
      std::printf("rank %d: served past the failing evaluation\n", world.rank());
      return 1;
    }
    const Eigen::VectorXd theta = m->params();
    Eigen::VectorXd g1, gP;
    const double v1 = m->objective(theta, &g1), vP = objective.evaluate(theta, &gP);
    const double rel = std::abs(vP - v1) / std::abs(v1);
    std::printf("evaluation 1 on %d ranks: objective %.12g, one process %.12g (rel %.2e)\n", world.size(), vP, v1, rel);
    if (!(rel <= 1e-10)) throw Error("mpi_abort: the evaluation before the failure disagrees with one process");
    objective.finish();
    row_share.arm();
    std::printf("evaluation 2: rank %d throws a plain error during its row statistics\n", failing_rank);
    std::fflush(stdout);
    objective.evaluate(theta, &gP);
    std::printf("rank 0: evaluation 2 returned; the job did not end\n");
    return 1;
  } catch (const std::exception& e) {
    // Not MpiWorld::abort: its message is what the script looks for, and must come from
    // the objective. Exiting without MPI_Finalize still makes mpirun end the other ranks.
    std::fprintf(stderr, "mpi_abort rank %d: an error escaped the objective: %s\n", world.rank(), e.what());
    std::fflush(stderr);
    std::_Exit(2);
  }
}
