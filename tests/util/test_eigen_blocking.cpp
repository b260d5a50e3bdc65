// Eigen's products cut their inner dimension into panels sized by the L1 cache it reads from
// CPUID, and a sum added in other panels has other last bits: fix_eigen_blocking (run at
// load time) sets fixed sizes, so that a product sums alike on every CPU.
#include <catch2/catch.hpp>

#include <Eigen/Core>

#include "util/eigen_blocking.h"

namespace {
// Links eigen_blocking.cpp (as every backend's constructor does) without calling it: its
// load-time setting is what the first case checks.
[[gnu::used]] void (*const linked)() = &tclvm::util::fix_eigen_blocking;

// Exact small integers over 1024: every term is exact, only the order of the sums rounds.
Eigen::MatrixXd integer_matrix(Eigen::Index rows, Eigen::Index cols, long salt) {
  Eigen::MatrixXd A(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) A(i, j) = double((i * 7919 + j * 104729 + salt * 31) % 2001 - 1000) / 1024;
  return A;
}
}  // namespace

TEST_CASE("Eigen's blocking is fixed before main, whatever the CPU's caches", "[util][portable]") {
  CHECK(Eigen::l1CacheSize() == tclvm::util::kEigenBlockingL1);
  CHECK(Eigen::l2CacheSize() == tclvm::util::kEigenBlockingL2);
  CHECK(Eigen::l3CacheSize() == tclvm::util::kEigenBlockingL3);
}

TEST_CASE("a long product's bits depend on the L1 size, so fixing it matters", "[util][portable]") {
  // Inner dimension 3000: several panels at a 32 KiB L1, fewer at a CPU's 48 KiB.
  const Eigen::MatrixXd A = integer_matrix(24, 3000, 1), B = integer_matrix(3000, 24, 2);
  // Scaled off the integers, so that the running sums round.
  const auto product = [&] { return Eigen::MatrixXd((A.array() * 1.0000001).matrix() * B); };
  const Eigen::MatrixXd fixed = product();
  Eigen::setCpuCacheSizes(48 * 1024, 1024 * 1024, 32 * 1024 * 1024);  // an AMD EPYC (Zen 5) reads these
  const Eigen::MatrixXd other = product();
  Eigen::setCpuCacheSizes(tclvm::util::kEigenBlockingL1, tclvm::util::kEigenBlockingL2, tclvm::util::kEigenBlockingL3);
  const Eigen::MatrixXd again = product();
  CHECK(again == fixed);
  CHECK((other - fixed).cwiseAbs().maxCoeff() > 0);  // if this fails, the test shows nothing
  CHECK((other - fixed).cwiseAbs().maxCoeff() < 1e-9 * fixed.cwiseAbs().maxCoeff());
}
