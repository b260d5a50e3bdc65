// OpenCL's sums (kernels/reduce.cl) add their terms in one documented order: up to 64
// partials, partial g the 64-lane tree of its lanes' strided sums, the partials added on the
// host in order. The bits of every device sum (sum, trace, dot) follow from that order, and a
// training's digits follow from those bits, so the order is pinned here bit for bit against
// the same order on the host, at sizes around the lane and partial boundaries, whatever the
// number of work-groups that forms the partials.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "support/backends.h"
#include "support/random.h"
#include "compute/fitc_passes.h"
#include "compute/opencl/opencl_backend.h"

using namespace tclvm::compute;
using Eigen::MatrixXd;

namespace {

constexpr long kLanes = OpenClBackend::kLanes, kMaxPartials = OpenClBackend::kMaxPartials;

// The sum over k < count in the device's order, add(lane, k) adding term k to its lane.
template <class Add>
double in_device_order(long count, Add add) {
  const long partials = std::min(kMaxPartials, (count + kLanes - 1) / kLanes), step = partials * kLanes;
  double total = 0;
  for (long g = 0; g < partials; ++g) {
    double lane[kLanes] = {};
    for (long l = 0; l < kLanes; ++l)
      for (long k = g * kLanes + l; k < count; k += step) add(lane[l], k);
    for (long s = kLanes / 2; s > 0; s /= 2)
      for (long l = 0; l < s; ++l) lane[l] += lane[l + s];
    total += lane[0];
  }
  return total;
}

}  // namespace

TEST_CASE("OpenCL's sum, trace and dot add in the documented order, bit for bit", "[compute][opencl]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(cl);
  for (const long n : {1L, 63L, 64L, 65L, 4095L, 4096L, 4097L, 10001L, 300007L}) {
    INFO("entries " << n);
    // Terms of mixed sign and size, so that another order rounds differently.
    MatrixXd a = tclvm::test::gaussian_matrix(n, 1, 5), b = tclvm::test::gaussian_matrix(n, 1, 6);
    for (long i = 0; i < n; i += 7) a(i) *= 1e6;
    const DeviceMatrix ad = cl->upload(a), bd = cl->upload(b);
    CHECK(cl->sum(ad) == in_device_order(n, [&](double& lane, long k) { lane += a(k); }));
    // The device's compiler may fuse a dot's product and add (OpenCL C contracts by default):
    // with an FMA unit it does, so the sum is the same order of fused terms.
    const double dot = cl->dot(ad, bd);
    const double plain = in_device_order(n, [&](double& lane, long k) { lane += a(k) * b(k); }),
                 fused = in_device_order(n, [&](double& lane, long k) { lane = std::fma(a(k), b(k), lane); });
    CHECK((dot == plain || dot == fused));
  }
  for (const long m : {1L, 7L, 100L, 513L}) {
    INFO("trace of " << m << " x " << m);
    MatrixXd A = tclvm::test::gaussian_matrix(m, m, 7);
    A.diagonal() *= 1e3;
    const DeviceMatrix Ad = cl->upload(A);
    CHECK(cl->trace(Ad) == in_device_order(m, [&](double& lane, long k) { lane += A(k, k); }));
  }
}

TEST_CASE("sum_and_trace gives sum's and trace's bits, on every backend", "[compute]") {
  for (Backend* b : tclvm::test::test_backends()) {
    INFO(b->name());
    for (const long m : {1L, 9L, 100L, 300L}) {
      MatrixXd A = tclvm::test::gaussian_matrix(m, m, 9);
      A.diagonal() *= 1e3;
      const DeviceMatrix Ad = b->upload(A);
      const auto [s0, t0] = b->sum_and_trace_later(Ad, true, true)->answer();
      REQUIRE(s0);
      REQUIRE(t0);
      const double sum = *s0, trace = *t0;
      CHECK(sum == b->sum(Ad));
      CHECK(trace == b->trace(Ad));
      // Queued, answered after other work that reads (and reuses the scratch buffer): the
      // same bits, and only the reductions asked for.
      const DeviceMatrix other = b->upload(tclvm::test::gaussian_matrix(2 * m, 3, 4));
      auto only_trace = b->sum_and_trace_later(Ad, false, true), only_sum = b->sum_and_trace_later(Ad, true, false);
      const double s_other = b->sum(other);
      CHECK(s_other == b->sum(other));
      const auto [s1, t1] = only_trace->answer();
      const auto [s2, t2] = only_sum->answer();
      CHECK(!s1);
      REQUIRE(t1);
      CHECK(*t1 == trace);
      REQUIRE(s2);
      CHECK(*s2 == sum);
      CHECK(!t2);
      // Dropped unanswered: its read is waited for, nothing else changes.
      for (int i = 0; i < 5; ++i) b->sum_and_trace_later(Ad, true, true);
      CHECK(b->sum(Ad) == sum);
    }
    const DeviceMatrix wide = b->allocate(2, 3);
    CHECK_THROWS_WITH(b->sum_and_trace_later(wide, true, true), Catch::Matchers::Contains("not square"));
  }
}

TEST_CASE("the fused FITC gradient pass reads back sum(g) with Backend::sum's bits", "[compute][fitc][opencl]") {
  // The pass reduces the g it wrote with the backend's own reduction, into its results'
  // buffer (FitcPassGradient::sum_g_reduced): the diag gradient then takes it without a
  // round trip of its own, and must get the bits sum(g) would give. Row counts around the
  // reduction's partial boundaries.
  TCLVM_REQUIRE_OPENCL_BACKEND(cl);
  for (const Index N : {Index(5), Index(64), Index(2613), Index(4097 * 2)}) {
    INFO("N " << N);
    const Index D = 3, M = 7, q = 2;
    const MatrixXd Y = tclvm::test::gaussian_matrix(N, D, 21);
    const auto passes = cl->make_fitc_passes(Y, M, q);
    REQUIRE(passes);
    const FitcCrossForm k{Eigen::VectorXd::Constant(q, 0.7), 1.3, 0.2};
    const MatrixXd Linv = MatrixXd::Identity(M, M) * 0.9;
    auto X = cl->upload(tclvm::test::gaussian_matrix(N, q, 22)), Z = cl->upload(tclvm::test::gaussian_matrix(M, q, 23));
    auto dKff = cl->upload(MatrixXd::Constant(N, 1, 1.5));
    passes->statistics({X, Z, dKff, k, Linv, 0.1});
    auto dX = cl->allocate(N, q), g = cl->allocate(N, 1);
    cl->fill(0, dX);
    const MatrixXd Ainv = MatrixXd::Identity(M, M) * 0.5, c = tclvm::test::gaussian_matrix(M, D, 24),
                   Valpha = tclvm::test::gaussian_matrix(M, D, 25);
    const FitcPassGradient r = passes->gradient({Ainv, c, Valpha, dX, g, nullptr});
    REQUIRE(r.sum_g_reduced);
    CHECK(*r.sum_g_reduced == cl->sum(g));
  }
}
