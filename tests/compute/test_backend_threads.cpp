// A backend called from several threads at once, each on its own matrices (the objective's
// terms at once, util/concurrent_tasks.h): every thread gets what it gets alone, bit for bit.
// OpenClBackend gives each thread its own queue and kernel objects (a kernel's arguments are
// per object, so one shared kernel would race); the CPU backend has no state to share.
#include <catch2/catch.hpp>

#include <random>
#include <thread>

#include "support/backends.h"
#include "support/random.h"

using namespace tclvm::compute;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
// A chain of the operations the FITC terms use: a cross block, a product (CLBlast on OpenCL),
// reductions and a contraction back to the inputs; returns every result, downloaded.
std::vector<MatrixXd> chain(Backend& b, const MatrixXd& Xh, const MatrixXd& Zh) {
  const VectorXd w = VectorXd::Constant(Xh.cols(), 0.7);
  DeviceMatrix X = b.upload(Xh), Z = b.upload(Zh), K = b.allocate(Xh.rows(), Zh.rows());
  b.sqexp_cross(X, Z, w, 1.3, K);
  DeviceMatrix KtK = b.allocate(Zh.rows(), Zh.rows());
  b.gemm(Transpose::Yes, Transpose::No, 1.0, K, K, 0.0, KtK);
  DeviceMatrix dX = b.allocate(Xh.rows(), Xh.cols());
  b.fill(0, dX);
  VectorXd dw = VectorXd::Zero(Xh.cols());
  double dvar = 0;
  b.sqexp_contract(X, Z, w, 1.3, K, &dX, nullptr, &dw, &dvar);
  DeviceMatrix dots = b.allocate(Zh.rows(), 1);
  b.column_dots(K, K, dots);
  MatrixXd sums(1, 3);
  sums << b.sum(K), b.dot(K, K), dvar;
  return {b.download(K), b.download(KtK), b.download(dX), b.download(dots), dw, sums};
}
}  // namespace

TEST_CASE("a backend used by several threads at once gives each what it gets alone", "[compute][threads]") {
  for (Backend* b : tclvm::test::test_backends()) {
    CAPTURE(b->name());
    constexpr int kThreads = 3;
    std::vector<MatrixXd> X, Z;
    std::vector<std::vector<MatrixXd>> alone;
    std::mt19937 rng(10);
    for (int t = 0; t < kThreads; ++t) {
      X.push_back(tclvm::test::uniform_matrix(rng, 150 + 37 * t, 3));
      Z.push_back(tclvm::test::uniform_matrix(rng, 20 + 3 * t, 3));
      alone.push_back(chain(*b, X[t], Z[t]));
    }
    std::vector<int> mismatches(kThreads, 0);
    std::vector<std::string> errors(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        try {
          for (int round = 0; round < 15; ++round) {
            const auto got = chain(*b, X[t], Z[t]);
            for (std::size_t i = 0; i < got.size(); ++i)
              if (!(got[i].array() == alone[t][i].array()).all()) ++mismatches[t];
          }
          b->finish();
        } catch (const std::exception& e) {
          errors[t] = e.what();
        }
      });
    for (auto& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t) {
      CAPTURE(t);
      CHECK(errors[t].empty());
      CHECK(mismatches[t] == 0);
    }
  }
}
