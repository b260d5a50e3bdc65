#include <catch2/catch.hpp>

#include "support/random.h"

#include <random>

#include "constraints/back_constraint.h"
#include "constraints/mlp_back_constraint.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm::constraints;

TEST_CASE("MLP back-constraint gradient matches finite differences", "[constraints][mlp][gradient]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(15, 4, 1);
  const Eigen::MatrixXd W = tclvm::test::gaussian_matrix(15, 3, 2);  // dL/dX weights: L = sum W .* X
  MlpBackConstraint mlp({0, 2}, F, 5, 3);
  mlp.fit(tclvm::test::gaussian_matrix(15, 3, 4));
  auto f = [&](const Eigen::VectorXd& p, Eigen::VectorXd* g) {
    MlpBackConstraint m = mlp;
    m.set_params(p);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(15, 3);
    m.map(X);
    // A nonlinear loss so that dX varies with the parameters.
    const double value = (W.array() * X.array()).sum() + 0.5 * X.squaredNorm();
    if (g) {
      g->setZero(p.size());
      const Eigen::MatrixXd dX = W + X;
      m.gradient(dX, *g);
    }
    return value;
  };
  auto r = tclvm::check_gradient(f, mlp.params());
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("MLP back-constraint sets only its own dimensions and maps new points", "[constraints][mlp]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(20, 3, 5);
  MlpBackConstraint mlp({1}, F, 4, 7);
  const Eigen::MatrixXd X0 = tclvm::test::gaussian_matrix(20, 3, 6);
  mlp.fit(X0);
  Eigen::MatrixXd X = Eigen::MatrixXd::Constant(20, 3, 42.0);
  mlp.map(X);
  CHECK((X.col(0).array() == 42.0).all());
  CHECK((X.col(2).array() == 42.0).all());
  const Eigen::MatrixXd again = mlp.map_new(F);
  CHECK((again.col(0) - X.col(1)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("MLP fit reproduces a target the network can represent", "[constraints][mlp]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(40, 2, 8);
  Eigen::MatrixXd X0(40, 1);
  X0.col(0) = 2.0 * F.col(0) - F.col(1) + Eigen::VectorXd::Constant(40, 0.5);  // linear in F
  MlpBackConstraint mlp({0}, F, 30, 9);
  mlp.fit(X0);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(40, 1);
  mlp.map(X);
  CHECK((X - X0).norm() / X0.norm() < 0.05);
}

TEST_CASE("MLP back-constraint rejects bad input", "[constraints][mlp][errors]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(5, 2, 10);
  CHECK_THROWS_WITH(MlpBackConstraint({0}, F, 0), Catch::Contains("hidden units"));
  Eigen::MatrixXd bad = F;
  bad(2, 1) = std::nan("");
  CHECK_THROWS_WITH(MlpBackConstraint({0}, bad, 3), Catch::Contains("NaN"));
  MlpBackConstraint mlp({0}, F, 3);
  CHECK_THROWS_WITH(mlp.set_params(Eigen::VectorXd::Zero(2)), Catch::Contains("expected"));
  CHECK_THROWS_WITH(mlp.map_new(Eigen::MatrixXd::Zero(1, 5)), Catch::Contains("columns"));
}

TEST_CASE("BackConstraintSet packs mappings and refuses overlapping dimensions", "[constraints]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(10, 3, 11);
  BackConstraintSet set;
  set.add(std::make_unique<MlpBackConstraint>(std::vector<int>{0}, F, 2));
  set.add(std::make_unique<MlpBackConstraint>(std::vector<int>{2}, F, 3));
  CHECK(set.free_dims(4) == std::vector<int>{1, 3});
  CHECK_THROWS_WITH(set.add(std::make_unique<MlpBackConstraint>(std::vector<int>{2}, F, 3)),
                    Catch::Contains("latent dimension 2"));
  CHECK(set.num_params() == (3 * 2 + 2 + 2 + 1) + (3 * 3 + 3 + 3 + 1));
  Eigen::VectorXd p = Eigen::VectorXd::LinSpaced(set.num_params(), -1, 1);
  set.set_params(p);
  CHECK((set.params() - p).norm() == 0.0);
  BackConstraintSet copy = set;
  CHECK((copy.params() - p).norm() == 0.0);
}
