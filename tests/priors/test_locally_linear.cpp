// The locally linear prior: the weights of eq. 4 (exact on locally linear data, rows
// summing to 1, neighbours by the right distance), transitions changing neighbourhoods,
// and the prior's gradient.
#include <catch2/catch.hpp>

#include "support/random.h"

#include <random>

#include "priors/locally_linear.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::priors;

TEST_CASE("LLE weights reconstruct points on a line exactly and sum to one", "[priors][lle]") {
  // Points on a 1-D line embedded in 3-D: each interior point is the mean of its two
  // neighbours, so K = 2 weights are (1/2, 1/2).
  Eigen::MatrixXd F(10, 3);
  for (int i = 0; i < 10; ++i) F.row(i) = Eigen::RowVector3d(1, 2, -1) * i;
  LocallyLinearOptions o;
  o.neighbours = 2;
  o.regularisation = 1e-9;
  const SparseMatrix W = locally_linear_weights(F, o);
  const Eigen::MatrixXd Wd = W;
  for (int i = 0; i < 10; ++i) CHECK(Wd.row(i).sum() == Approx(1.0).margin(1e-12));
  CHECK(Wd(4, 3) == Approx(0.5).margin(1e-6));
  CHECK(Wd(4, 5) == Approx(0.5).margin(1e-6));
  CHECK((F.row(4) - Wd.row(4) * F).norm() < 1e-6);
}

TEST_CASE("LLE weights use the K nearest neighbours of each point", "[priors][lle]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(30, 4, 1);
  LocallyLinearOptions o;
  o.neighbours = 5;
  const Eigen::MatrixXd W = Eigen::MatrixXd(locally_linear_weights(F, o));
  for (int i = 0; i < 30; ++i) {
    std::vector<std::pair<double, int>> d;
    for (int j = 0; j < 30; ++j)
      if (j != i) d.emplace_back((F.row(i) - F.row(j)).squaredNorm(), j);
    std::sort(d.begin(), d.end());
    for (int k = 0; k < 5; ++k) CHECK(W(i, d[k].second) != 0.0);
    CHECK((W.row(i).array() != 0).count() == 5);
    CHECK(W(i, i) == 0.0);
  }
}

TEST_CASE("transition sets make transition points each other's neighbours", "[priors][lle][transitions]") {
  // Two "sequences" far apart; point 2 of the first and point 12 of the second are in the
  // same transition set.
  Eigen::MatrixXd F(20, 2);
  for (int i = 0; i < 10; ++i) F.row(i) = Eigen::RowVector2d(i, 0);
  for (int i = 10; i < 20; ++i) F.row(i) = Eigen::RowVector2d(i - 10, 100);
  LocallyLinearOptions o;
  o.neighbours = 3;
  Eigen::MatrixXd W = Eigen::MatrixXd(locally_linear_weights(F, o));
  CHECK(W(2, 12) == 0.0);
  o.transition_sets = {{2, 12}};
  W = Eigen::MatrixXd(locally_linear_weights(F, o));
  CHECK(W(2, 12) != 0.0);
  CHECK(W(12, 2) != 0.0);
  CHECK(W(3, 13) == 0.0);  // points outside the set keep their neighbourhoods
}

TEST_CASE("a transition point is reconstructed from its set partners alone, alike (eq. 7)", "[priors][lle][transitions]") {
  // Three sequences; points 2, 12 and 22 are in one set. Point 12's poses are nearer to
  // point 2's than to 22's, yet both partners weigh alike: eq. 7's covariance between set
  // partners is 1 - exp(0) = 0 whatever the features.
  Eigen::MatrixXd F(30, 2);
  for (int i = 0; i < 10; ++i) {
    F.row(i) = Eigen::RowVector2d(i, 0);
    F.row(i + 10) = Eigen::RowVector2d(i, 1);
    F.row(i + 20) = Eigen::RowVector2d(i, 50);
  }
  LocallyLinearOptions o;
  o.neighbours = 4;
  o.transition_sets = {{2, 12, 22}};
  const Eigen::MatrixXd W = Eigen::MatrixXd(locally_linear_weights(F, o));
  for (int i : {2, 12, 22}) {
    INFO("point " << i);
    CHECK((W.row(i).array() != 0).count() == 2);
    CHECK(W.row(i).sum() == Approx(1));
  }
  CHECK(W(12, 2) == Approx(0.5));
  CHECK(W(12, 22) == Approx(0.5));
  CHECK((W.row(3).array() != 0).count() == 4);  // not in a set: K neighbours by the features
  // A set of one has no partner: the features decide.
  o.transition_sets = {{5}};
  CHECK((Eigen::MatrixXd(locally_linear_weights(F, o)).row(5).array() != 0).count() == 4);
}

TEST_CASE("locally linear prior gradient matches finite differences", "[priors][lle][gradient]") {
  const Eigen::MatrixXd Y = tclvm::test::gaussian_matrix(25, 5, 2);
  const Eigen::MatrixXd phase = tclvm::test::gaussian_matrix(25, 1, 3);
  LocallyLinearOptions o;
  o.neighbours = 4;
  const SparseMatrix W0 = locally_linear_weights(Y, o);
  const SparseMatrix Wc = locally_linear_weights(phase.array().cos().matrix(), o);
  LocallyLinearPrior prior({0, 2}, {W0, Wc}, 0.7);
  const Eigen::MatrixXd X = tclvm::test::gaussian_matrix(25, 3, 4);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const Eigen::MatrixXd Xm = x.reshaped(25, 3);
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(25, 3);
    const double v = prior.evaluate(Xm, g ? &dX : nullptr);
    if (g) *g = dX.reshaped();
    return v;
  };
  const auto r = check_gradient(f, X.reshaped());
  INFO(r.report());
  CHECK(r.ok);
  // Dimension 1 is free: no gradient.
  Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(25, 3);
  prior.evaluate(X, &dX);
  CHECK(dX.col(1).norm() == 0.0);
}

TEST_CASE("locally linear prior rejects bad input", "[priors][lle][errors]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(5, 2, 5);
  LocallyLinearOptions o;
  o.neighbours = 5;
  CHECK_THROWS_WITH(locally_linear_weights(F, o), Catch::Contains("neighbours must be in"));
  o.neighbours = 2;
  Eigen::MatrixXd bad = F;
  bad(1, 1) = std::nan("");
  CHECK_THROWS_WITH(locally_linear_weights(bad, o), Catch::Contains("NaN"));
  const SparseMatrix W = locally_linear_weights(F, o);
  CHECK_THROWS_WITH(LocallyLinearPrior({0}, {W}, 0.0), Catch::Contains("sigma"));
  LocallyLinearPrior p({3}, {W}, 1.0);
  CHECK_THROWS_WITH(p.evaluate(Eigen::MatrixXd::Zero(5, 2), nullptr), Catch::Contains("dimension 3"));
}
