#pragma once
// The processes of one `mpirun -np P` job (MPI_COMM_WORLD) and the few collective
// operations data-parallel training uses, each on doubles, integers or strings so that no
// caller sees an MPI type. Rank 0 is the one that reads flags, drives the optimiser and
// writes files; every call here is collective (every rank makes it, in the same order).
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "likelihood/row_share.h"

namespace tclvm::parallel {

class MpiWorld {
 public:
  // MPI_Init (once per process); MPI_Finalize in the destructor, unless it runs because
  // of an exception: then the process ends with its error and mpirun ends the other ranks
  // (MPI_Finalize would wait for them). MPI errors abort the job with MPI's message (the
  // default handler), so no rank waits for a dead one.
  MpiWorld(int* argc, char*** argv);
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }

  // Ends every rank of the job with this message (on stderr, naming the rank), for errors
  // after which the ranks could no longer take part in the same collectives.
  [[noreturn]] void abort(const std::string& message) const;

  void broadcast(double* data, std::size_t n) const;
  void broadcast(std::vector<std::int64_t>& v) const;  // resized on the other ranks
  void broadcast(std::string& s, int from = 0) const;  // from: the rank that sends
  void broadcast(Eigen::MatrixXd& m) const;             // shape included
  std::int64_t broadcast(std::int64_t v) const;
  // Sums data over every rank into every rank's data (in place).
  void sum(double* data, std::size_t n) const;
  // Sums data over every rank into rank 0's data; the others' data is left as it was.
  void sum_to_root(double* data, std::size_t n) const;
  // The largest value over every rank, on every rank.
  std::int64_t max(std::int64_t v) const;
  // The largest of each entry over every rank into every rank's data (in place).
  void max(double* data, std::size_t n) const;
  // The sum of v over the ranks before this one (0 on rank 0): where its rows start.
  std::int64_t sum_before(std::int64_t v) const;
  // Rows of every rank stacked in rank order on rank 0 (same column count everywhere);
  // the others get an empty matrix.
  Eigen::MatrixXd gather_rows(const Eigen::MatrixXd& rows) const;
  // Rank r gets rows [starts[r], starts[r + 1]) of rank 0's matrix (starts: size() + 1
  // entries, known to every rank; `all` is read on rank 0 only).
  Eigen::MatrixXd scatter_rows(const Eigen::MatrixXd& all, const std::vector<std::int64_t>& starts,
                               Eigen::Index cols) const;
  // Strings of every rank in rank order on rank 0 (empty elsewhere).
  std::vector<std::string> gather_strings(const std::vector<std::string>& mine) const;

 private:
  int rank_ = 0, size_ = 1;
};

// One rank's rows of a likelihood split across the ranks (likelihood/row_share.h): the
// statistics are summed with MPI_Allreduce; rank shared_terms_rank (0 unless a likelihood
// has no rows there, as a GPDM activity may not) adds the shared terms. A failure on any
// rank becomes the same NumericalError on every rank, naming that rank's message.
class MpiRowShare final : public likelihood::RowShare {
 public:
  explicit MpiRowShare(const MpiWorld& world, int shared_terms_rank = 0)
      : world_(world), shared_terms_rank_(shared_terms_rank) {}
  void sum(double* data, std::size_t n, const std::string& failure) override;
  bool adds_shared_terms() const override { return world_.rank() == shared_terms_rank_; }

 private:
  const MpiWorld& world_;
  int shared_terms_rank_;
  std::vector<double> buffer_;
};

}  // namespace tclvm::parallel
