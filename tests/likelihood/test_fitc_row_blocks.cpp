// The seam fitc_factors.h documents for distributing FITC's rows: each row block's
// FitcStatistics and FitcGradientSums, combined by operator+=, equal the sums of one
// likelihood on all the rows (to 1e-12), and give the same value, dX, dZ and kernel
// gradient; sums of a different shape are refused, naming both.
#include <catch2/catch.hpp>

#include "likelihood/fitc_likelihood.h"
#include "likelihood_helpers.h"
#include "support/backends.h"
#include "support/compare.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::test;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// Stages 1, 2 of one likelihood on rows [begin, begin + n) of X, Y.
struct Block {
  compute::Backend& b;
  likelihood::FitcLikelihood lik;
  compute::DeviceMatrix X, Z, dX, dZ;
  likelihood::LikelihoodGradient grad;
  Block(compute::Backend& backend, const MatrixXd& Xall, const MatrixXd& Yall, Eigen::Index begin, Eigen::Index n,
        const MatrixXd& Zh)
      : b(backend), lik(backend, Yall.middleRows(begin, n)), X(b.upload(Xall.middleRows(begin, n))), Z(b.upload(Zh)),
        dX(b.allocate(n, Xall.cols())), dZ(b.allocate(Zh.rows(), Zh.cols())) {
    b.fill(0, dX);
    b.fill(0, dZ);
    grad.dX = &dX;
    grad.dZ = &dZ;
  }
  likelihood::FitcStatistics statistics(const covariance::Covariance& k, double log_beta) {
    lik.factorise_inducing(Z, k);
    return lik.row_statistics(X, Z, k, log_beta);
  }
  likelihood::FitcGradientSums gradient(const covariance::Covariance& k) {
    grad.dparams.setZero(k.num_params());
    return lik.row_gradient(X, Z, k, grad);
  }
};

}  // namespace

TEST_CASE("FITC statistics and gradient sums of row blocks add up to the whole data's", "[likelihood][fitc]") {
  std::vector<compute::Backend*> backends = test_backends();  // their FITC row passes
  backends.push_back(&unfused_cpu_backend());                 // and the unfused stages
  for (compute::Backend* b : backends) {
    INFO("backend " << b->name() << (b == &unfused_cpu_backend() ? " (unfused)" : ""));
    const Eigen::Index N = 61, M = 9, q = 2, D = 3, split = 23;  // uneven blocks
    MatrixXd X, Y;
    make_data(N, q, D, 5, X, Y);
    const MatrixXd Z = 1.1 * MatrixXd::Random(M, q);
    auto k = rbf_bias_white(static_cast<int>(q), 1.3, 0.9, 0.2, 0.05);
    const double log_beta = std::log(30.0);

    Block whole(*b, X, Y, 0, N, Z), first(*b, X, Y, 0, split, Z), second(*b, X, Y, split, N - split, Z);
    const likelihood::FitcStatistics all = whole.statistics(*k, log_beta);
    likelihood::FitcStatistics sum;  // empty: the first += takes the block as it is
    sum += first.statistics(*k, log_beta);
    CHECK(sum.rows == split);
    sum += second.statistics(*k, log_beta);
    CHECK(sum.rows == N);
    CHECK(rel(sum.VLV, all.VLV) <= 1e-12);
    CHECK(rel(sum.VLY, all.VLY) <= 1e-12);
    CHECK(rel(sum.yLy, all.yLy) <= 1e-12);
    CHECK(rel(sum.log_det_lambda, all.log_det_lambda) <= 1e-12);

    // Stage 3 from the combined sums gives each block the whole data's value ...
    const double value = whole.lik.combine(all);
    CHECK(rel(first.lik.combine(sum), value) <= 1e-12);
    CHECK(rel(second.lik.combine(sum), value) <= 1e-12);

    // ... and stage 4's sums over the blocks are the whole data's.
    const likelihood::FitcGradientSums gall = whole.gradient(*k);
    likelihood::FitcGradientSums gsum;
    gsum += first.gradient(*k);
    gsum += second.gradient(*k);
    CHECK(rel(gsum.VwV, gall.VwV) <= 1e-12);
    CHECK(rel(gsum.sum_g, gall.sum_g) <= 1e-12);
    CHECK(rel(gsum.ddiag, gall.ddiag) <= 1e-12);

    // Stage 5 from them: the same kernel and beta gradient, dZ summed over the blocks,
    // dX the blocks' rows.
    VectorXd dparams_blocks = first.grad.dparams + second.grad.dparams;
    first.grad.dparams = dparams_blocks;
    whole.lik.finish_gradient(gall, whole.Z, *k, log_beta, whole.grad);
    first.lik.finish_gradient(gsum, first.Z, *k, log_beta, first.grad);
    CHECK(rel(first.grad.dparams, whole.grad.dparams) <= 1e-12);
    CHECK(rel(first.grad.dlog_beta, whole.grad.dlog_beta) <= 1e-12);
    const MatrixXd dZ = b->download(first.dZ) + b->download(second.dZ);
    CHECK(rel(dZ, b->download(whole.dZ)) <= 1e-12);
    MatrixXd dX(N, q);
    dX << b->download(first.dX), b->download(second.dX);
    CHECK(rel(dX, b->download(whole.dX)) <= 1e-12);
  }
}

TEST_CASE("FITC sums of another shape are refused naming both", "[likelihood][fitc][errors]") {
  likelihood::FitcStatistics a{MatrixXd::Zero(4, 4), MatrixXd::Zero(4, 2), 0, 0, 10};
  const likelihood::FitcStatistics b{MatrixXd::Zero(5, 5), MatrixXd::Zero(5, 2), 0, 0, 10};
  const likelihood::FitcStatistics c{MatrixXd::Zero(4, 4), MatrixXd::Zero(4, 3), 0, 0, 10};
  CHECK_THROWS_WITH(a += b, Contains("statistics of 5 inducing points and 2 outputs to 4 and 2"));
  CHECK_THROWS_WITH(a += c, Contains("statistics of 4 inducing points and 3 outputs to 4 and 2"));
  CHECK(a.rows == 10);  // unchanged by the refusals
  likelihood::FitcGradientSums g{MatrixXd::Zero(4, 4), 0, VectorXd::Zero(3)};
  const likelihood::FitcGradientSums more_points{MatrixXd::Zero(6, 6), 0, VectorXd::Zero(3)};
  const likelihood::FitcGradientSums fewer_params{MatrixXd::Zero(4, 4), 0, VectorXd::Zero(2)};
  CHECK_THROWS_WITH(g += more_points, Contains("sums of 6 inducing points to 4"));
  CHECK_THROWS_WITH(g += fewer_params, Contains("FitcGradientSums: cannot add"));
}
