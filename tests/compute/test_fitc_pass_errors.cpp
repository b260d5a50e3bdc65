// The fused FITC passes check their calls at the boundary (compute/fitc_passes.h): a call
// whose arguments do not match the shapes the passes were made for is a tclvm::Error
// naming the call and those shapes, on every backend, before any work is queued.
#include <catch2/catch.hpp>

#include "support/backends.h"
#include "util/error.h"

using namespace tclvm::compute;
using Catch::Matchers::Contains;
using Eigen::MatrixXd;

TEST_CASE("fused FITC passes refuse arguments of other shapes, naming the passes' shapes", "[compute][errors][fitc]") {
  const Index N = 10, D = 2, M = 3, q = 2;
  const MatrixXd Y = MatrixXd::Random(N, D);
  for (Backend* b : tclvm::test::test_backends()) {
    INFO(b->name());
    const auto passes = b->make_fitc_passes(Y, M, q);
    REQUIRE(passes);  // both backends have them by default
    const std::string shapes = "(N 10, M 3, D 2, q 2)";
    CHECK_THROWS_WITH(passes->set_outputs(MatrixXd::Zero(N, D + 1)),
                      Contains("fused FITC passes: outputs are 10x3, expected 10x2"));
    const FitcCrossForm k{Eigen::VectorXd::Ones(q), 1.0, 0.1};
    const MatrixXd Linv = MatrixXd::Identity(M, M);
    auto X = b->upload(MatrixXd::Random(N, q)), Z = b->upload(MatrixXd::Random(M, q));
    auto dKff = b->upload(MatrixXd::Ones(N, 1));
    auto Xwide = b->upload(MatrixXd::Random(N, q + 1)), dKshort = b->upload(MatrixXd::Ones(N - 1, 1));
    CHECK_THROWS_WITH(passes->gradient({Linv, MatrixXd::Zero(M, D), MatrixXd::Zero(M, D), X, dKff, nullptr}),
                      Contains("run statistics() first"));
    CHECK_THROWS_WITH(passes->statistics({Xwide, Z, dKff, k, Linv, 0.1}),
                      Contains("fused FITC statistics: shapes do not match the passes " + shapes));
    CHECK_THROWS_WITH(passes->statistics({X, Z, dKshort, k, Linv, 0.1}), Contains(shapes));
    CHECK_THROWS_WITH(passes->statistics({X, Z, dKff, k, MatrixXd::Identity(M + 1, M + 1), 0.1}), Contains(shapes));
    // A well-shaped statistics call, then gradient calls with a wrong dX, c or dY.
    passes->statistics({X, Z, dKff, k, Linv, 0.1});
    auto dX = b->allocate(N, q), g = b->allocate(N, 1), dXwide = b->allocate(N, q + 1);
    auto dYshort = b->allocate(N - 1, D);
    const MatrixXd c = MatrixXd::Zero(M, D);
    CHECK_THROWS_WITH(passes->gradient({Linv, c, c, dXwide, g, nullptr}),
                      Contains("fused FITC gradient: shapes do not match the passes " + shapes));
    CHECK_THROWS_WITH(passes->gradient({Linv, MatrixXd::Zero(M, D + 1), c, dX, g, nullptr}), Contains(shapes));
    CHECK_THROWS_WITH(passes->gradient({Linv, c, c, dX, g, &dYshort}), Contains(shapes));
  }
}
