#include "covariance/checks.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include "util/error.h"

namespace tclvm::covariance {
namespace {
std::string shape(Index r, Index c) { return std::to_string(r) + "x" + std::to_string(c); }
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::atomic<std::uint64_t> input_checks{0};
thread_local std::vector<const DeviceMatrix*> trusted;  // CheckedInputs' matrices on this thread

[[noreturn]] void not_finite(const std::string& who, const char* arg, const DeviceMatrix& X) {
  throw Error(who + ": argument " + arg + " (" + shape(X.rows(), X.cols()) + ") contains NaN or infinite entries");
}

void check_finite(Backend& b, const std::string& who, const char* arg, const DeviceMatrix& X) {
  input_checks.fetch_add(1, std::memory_order_relaxed);
  if (!b.all_finite(X)) not_finite(who, arg, X);
}
}  // namespace

std::uint64_t input_checks_run() { return input_checks.load(std::memory_order_relaxed); }

CheckedInputs::CheckedInputs(Backend& b, const std::string& who,
                             std::initializer_list<std::pair<const char*, const DeviceMatrix*>> inputs, Answer when)
    : outer_(trusted.size()), who_(who) {
  std::vector<const DeviceMatrix*> matrices;
  for (const auto& [arg, X] : inputs) {
    if (!X || X->empty() || std::find(trusted.begin(), trusted.end(), X) != trusted.end() ||
        std::find(matrices.begin(), matrices.end(), X) != matrices.end())
      continue;
    todo_.emplace_back(arg, X);
    matrices.push_back(X);
  }
  if (todo_.empty()) return;
  // All of them at once (one device round trip, or none of its own: Later); the first bad
  // one in the list is named.
  input_checks.fetch_add(todo_.size(), std::memory_order_relaxed);
  pending_ = b.all_finite_each_later(matrices);
  if (when == Answer::Now) confirm();
  trusted.insert(trusted.end(), matrices.begin(), matrices.end());
}

void CheckedInputs::confirm() {
  if (!pending_) return;
  const std::vector<bool> finite = pending_->answer();
  pending_.reset();
  for (std::size_t i = 0; i < todo_.size(); ++i)
    if (!finite[i]) not_finite(who_, todo_[i].first, *todo_[i].second);
}

CheckedInputs::~CheckedInputs() { trusted.resize(outer_); }

void check_input(Backend& b, const std::string& who, const char* arg, const DeviceMatrix& X,
                 Index dim) {
  if (X.empty()) throw Error(who + ": argument " + arg + " is an empty (unallocated) matrix");
  if (X.cols() != dim)
    throw Error(who + ": argument " + arg + " is " + shape(X.rows(), X.cols()) + ", expected " +
                std::to_string(dim) + " columns (the covariance's input dimension)");
  if (std::find(trusted.begin(), trusted.end(), &X) == trusted.end()) check_finite(b, who, arg, X);
}

void check_block(const std::string& who, const char* arg, const DeviceMatrix& M, Index rows,
                 Index cols) {
  if (M.empty()) throw Error(who + ": argument " + arg + " is an empty (unallocated) matrix");
  if (M.rows() != rows || M.cols() != cols)
    throw Error(who + ": argument " + arg + " is " + shape(M.rows(), M.cols()) + ", expected " +
                shape(rows, cols));
}

void check_dparams(const std::string& who, Eigen::Ref<Eigen::VectorXd> dparams, Index n) {
  if (dparams.size() != n)
    throw Error(who + ": dparams has " + std::to_string(dparams.size()) + " entries, expected " +
                std::to_string(n) + " (num_params())");
}

double require_positive(const std::string& who, const std::string& param, double value) {
  if (!std::isfinite(value) || value <= 0)
    throw Error(who + ": hyperparameter " + param + " must be positive and finite, got " +
                num(value));
  return value;
}

double positive_from_log(const std::string& who, const std::string& param, double log_value) {
  const double v = std::exp(log_value);
  if (!std::isfinite(log_value) || !std::isfinite(v) || v <= 0)
    throw Error(who + ": log " + param + " = " + num(log_value) +
                " gives a hyperparameter that is not positive and finite");
  return v;
}

void scaled_row_norms(Backend& b, const DeviceMatrix& A, double scale, DeviceMatrix& d) {
  DeviceMatrix sq = b.allocate(A.rows(), A.cols());
  b.copy(A, sq);
  b.hadamard(A, sq);
  DeviceMatrix ones = b.allocate(A.cols(), 1);
  b.fill(1, ones);
  b.gemv(compute::Transpose::No, scale, sq, ones, 0, d);
}

void check_cross_gradient_args(Backend& b, const std::string& who, const DeviceMatrix& X, const DeviceMatrix& Z,
                               const DeviceMatrix& G, const DeviceMatrix* dX, const DeviceMatrix* dZ,
                               Eigen::Ref<Eigen::VectorXd> dparams, Index dim, Index n) {
  check_input(b, who, "X", X, dim);
  check_input(b, who, "Z", Z, dim);
  check_block(who, "G", G, X.rows(), Z.rows());
  if (dX) check_block(who, "dX", *dX, X.rows(), dim);
  if (dZ) check_block(who, "dZ", *dZ, Z.rows(), dim);
  check_dparams(who, dparams, n);
}

void check_square_gradient_args(Backend& b, const std::string& who, const DeviceMatrix& X, const DeviceMatrix& G,
                                const DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams, Index dim, Index n) {
  check_input(b, who, "X", X, dim);
  check_block(who, "G", G, X.rows(), X.rows());
  if (dX) check_block(who, "dX", *dX, X.rows(), dim);
  check_dparams(who, dparams, n);
}

void check_diag_gradient_args(Backend& b, const std::string& who, const DeviceMatrix& X, const DeviceMatrix& g,
                              const DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams, Index dim, Index n) {
  check_input(b, who, "X", X, dim);
  check_block(who, "g", g, X.rows(), 1);
  if (dX) check_block(who, "dX", *dX, X.rows(), dim);
  check_dparams(who, dparams, n);
}

}  // namespace tclvm::covariance
