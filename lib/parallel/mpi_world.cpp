#include "parallel/mpi_world.h"

#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>

#include "util/error.h"

#ifdef TCLVM_COVERAGE_BUILD
extern "C" void __gcov_dump(void);  // libgcov (GCC >= 11)
#endif

namespace tclvm::parallel {

namespace {
// MPI counts are int: a larger message is refused here rather than wrapped.
int count(std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw Error("MPI: a message of " + std::to_string(n) + " values exceeds MPI's int count");
  return static_cast<int>(n);
}
}  // namespace

MpiWorld::MpiWorld(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) MPI_Init(argc, argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  // Left by an exception (an error on this rank): MPI_Finalize would wait for ranks that
  // wait for this one. The process ends with its error instead, and mpirun ends the rest.
  if (std::uncaught_exceptions() > 0) return;
  int finalised = 0;
  MPI_Finalized(&finalised);
  if (!finalised) MPI_Finalize();
}

void MpiWorld::abort(const std::string& message) const {
  std::fprintf(stderr, "tclvm (MPI rank %d of %d): error: %s; ending the job\n", rank_, size_, message.c_str());
  std::fflush(stderr);
#ifdef TCLVM_COVERAGE_BUILD
  __gcov_dump();  // MPI_Abort ends the process without exit handlers, where gcov writes its counters
#endif
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::abort();  // MPI_Abort does not return; this keeps [[noreturn]] honest
}

void MpiWorld::broadcast(double* data, std::size_t n) const {
  MPI_Bcast(data, count(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

std::int64_t MpiWorld::broadcast(std::int64_t v) const {
  MPI_Bcast(&v, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  return v;
}

void MpiWorld::broadcast(std::vector<std::int64_t>& v) const {
  v.resize(static_cast<std::size_t>(broadcast(static_cast<std::int64_t>(v.size()))));
  MPI_Bcast(v.data(), count(v.size()), MPI_INT64_T, 0, MPI_COMM_WORLD);
}

void MpiWorld::broadcast(std::string& s, int from) const {
  std::int64_t n = static_cast<std::int64_t>(s.size());
  MPI_Bcast(&n, 1, MPI_INT64_T, from, MPI_COMM_WORLD);
  s.resize(static_cast<std::size_t>(n));
  MPI_Bcast(s.data(), count(s.size()), MPI_CHAR, from, MPI_COMM_WORLD);
}

void MpiWorld::broadcast(Eigen::MatrixXd& m) const {
  std::vector<std::int64_t> shape{m.rows(), m.cols()};
  broadcast(shape);
  m.resize(shape[0], shape[1]);
  broadcast(m.data(), static_cast<std::size_t>(m.size()));
}

void MpiWorld::sum(double* data, std::size_t n) const {
  MPI_Allreduce(MPI_IN_PLACE, data, count(n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

void MpiWorld::sum_to_root(double* data, std::size_t n) const {
  if (root())
    MPI_Reduce(MPI_IN_PLACE, data, count(n), MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  else
    MPI_Reduce(data, nullptr, count(n), MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
}

std::int64_t MpiWorld::max(std::int64_t v) const {
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT64_T, MPI_MAX, MPI_COMM_WORLD);
  return v;
}

void MpiWorld::max(double* data, std::size_t n) const {
  MPI_Allreduce(MPI_IN_PLACE, data, count(n), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

std::int64_t MpiWorld::sum_before(std::int64_t v) const {
  std::int64_t before = 0;
  MPI_Exscan(&v, &before, 1, MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
  return root() ? 0 : before;  // MPI_Exscan leaves rank 0's result undefined
}

Eigen::MatrixXd MpiWorld::gather_rows(const Eigen::MatrixXd& rows) const {
  // Row-major blocks, so that rank r's rows are one contiguous piece of the message.
  const std::int64_t cols = max(rows.cols());
  if (rows.cols() != cols && rows.rows() > 0)
    throw Error("MPI gather: rank " + std::to_string(rank_) + " has " + std::to_string(rows.cols()) +
                " columns, another " + std::to_string(cols));
  std::int64_t mine = rows.rows() * cols;
  std::vector<std::int64_t> counts(size_);
  MPI_Gather(&mine, 1, MPI_INT64_T, counts.data(), 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  std::vector<int> c(size_), displs(size_);
  std::int64_t total = 0;
  for (int r = 0; r < size_ && root(); ++r) {
    c[r] = count(counts[r]);
    displs[r] = count(total);
    total += counts[r];
  }
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> send = rows;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> all(root() ? total / std::max<std::int64_t>(cols, 1) : 0, cols);
  MPI_Gatherv(send.data(), count(mine), MPI_DOUBLE, all.data(), c.data(), displs.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return all;
}

Eigen::MatrixXd MpiWorld::scatter_rows(const Eigen::MatrixXd& all, const std::vector<std::int64_t>& starts,
                                       Eigen::Index cols) const {
  if (static_cast<int>(starts.size()) != size_ + 1)
    throw Error("MPI scatter: " + std::to_string(starts.size()) + " row starts for " + std::to_string(size_) + " ranks");
  std::vector<int> c(size_), displs(size_);
  for (int r = 0; r < size_; ++r) {
    c[r] = count(static_cast<std::size_t>((starts[r + 1] - starts[r]) * cols));
    displs[r] = count(static_cast<std::size_t>(starts[r] * cols));
  }
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> send;
  if (root()) send = all;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> mine(starts[rank_ + 1] - starts[rank_], cols);
  MPI_Scatterv(send.data(), c.data(), displs.data(), MPI_DOUBLE, mine.data(), c[rank_], MPI_DOUBLE, 0, MPI_COMM_WORLD);
  return mine;
}

std::vector<std::string> MpiWorld::gather_strings(const std::vector<std::string>& mine) const {
  std::string packed;
  for (const auto& s : mine) packed += s + '\n';
  const int n = count(packed.size());
  std::vector<int> sizes(size_), displs(size_);
  MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < size_ && root(); ++r) displs[r] = total, total += sizes[r];
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Gatherv(packed.data(), n, MPI_CHAR, all.data(), sizes.data(), displs.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < all.size()) {
    const std::size_t nl = all.find('\n', at);
    out.push_back(all.substr(at, nl - at));
    at = nl + 1;
  }
  return out;
}

void MpiRowShare::sum(double* data, std::size_t n, const std::string& failure) {
  // One reduction carries the statistics and the count of failed ranks.
  buffer_.assign(data, data + n);
  buffer_.push_back(failure.empty() ? 0.0 : 1.0);
  world_.sum(buffer_.data(), buffer_.size());
  std::copy(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n), data);
  if (buffer_.back() == 0) return;
  // Only after a failure: the lowest failing rank tells the others what went wrong.
  const int failing = static_cast<int>(-world_.max(failure.empty() ? -world_.size() : -world_.rank()));
  std::string message = failure;
  world_.broadcast(message, failing);
  throw NumericalError("MPI rank " + std::to_string(failing) + ": " + message);
}

}  // namespace tclvm::parallel
