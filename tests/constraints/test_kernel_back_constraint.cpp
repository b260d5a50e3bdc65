#include <catch2/catch.hpp>

#include "support/random.h"

#include <random>

#include "constraints/kernel_back_constraint.h"
#include "covariance/rbf.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm::constraints;
using tclvm::covariance::Rbf;

TEST_CASE("kernel back-constraint maps with K A + b and its gradient is exact", "[constraints][kbr][gradient]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(12, 3, 1);
  KernelBackConstraint kbr({1, 2}, F, std::make_unique<Rbf>(3, 0.5, 1.0));
  // The similarity matrix is the RBF on the features, computed independently here.
  const auto& K = kbr.similarity_matrix();
  CHECK(std::abs(K(3, 7) - std::exp(-0.25 * (F.row(3) - F.row(7)).squaredNorm())) < 1e-14);
  const Eigen::MatrixXd W = tclvm::test::gaussian_matrix(12, 3, 2);
  Eigen::VectorXd p0 = tclvm::test::gaussian_matrix(kbr.num_params(), 1, 3).col(0);
  auto f = [&](const Eigen::VectorXd& p, Eigen::VectorXd* g) {
    KernelBackConstraint m = kbr;
    m.set_params(p);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(12, 3);
    m.map(X);
    if (g) {
      g->setZero(p.size());
      m.gradient(W + X, *g);
    }
    return (W.array() * X.array()).sum() + 0.5 * X.squaredNorm();
  };
  auto r = tclvm::check_gradient(f, p0);
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("kernel back-constraint fit and map_new", "[constraints][kbr]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(30, 2, 4);
  Eigen::MatrixXd X0(30, 2);
  X0.col(0) = F.col(0).array().sin();  // smooth in the features
  X0.col(1) = F.col(1);
  KernelBackConstraint kbr({0}, F, std::make_unique<Rbf>(2, 1.0, 1.0));
  kbr.fit(X0);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(30, 2);
  kbr.map(X);
  CHECK((X.col(0) - X0.col(0)).norm() / X0.col(0).norm() < 1e-2);
  CHECK(X.col(1).norm() == 0.0);
  CHECK((kbr.map_new(F).col(0) - X.col(0)).cwiseAbs().maxCoeff() < 1e-10);
}

TEST_CASE("kernel back-constraint rejects bad input", "[constraints][kbr][errors]") {
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(5, 2, 5);
  CHECK_THROWS_WITH(KernelBackConstraint({0}, F, std::make_unique<Rbf>(3)), Catch::Contains("takes 3"));
  CHECK_THROWS_WITH(KernelBackConstraint({}, F, std::make_unique<Rbf>(2)), Catch::Contains("no latent"));
  Eigen::MatrixXd bad = F;
  bad(0, 0) = INFINITY;
  CHECK_THROWS_WITH(KernelBackConstraint({0}, bad, std::make_unique<Rbf>(2)), Catch::Contains("NaN"));
}

TEST_CASE("a cloned kernel back-constraint maps as the original and is independent of it", "[constraints][kbr]") {
  // BackConstraintSet copies (a model's copy) go through clone(); a clone that shared the
  // parameters, or lost the similarity, would move or break the original.
  const Eigen::MatrixXd F = tclvm::test::gaussian_matrix(10, 3, 6);
  KernelBackConstraint kbr({0, 2}, F, std::make_unique<Rbf>(3, 0.7, 1.0));
  kbr.set_params(tclvm::test::gaussian_matrix(kbr.num_params(), 1, 7).col(0));
  const std::unique_ptr<BackConstraint> copy = kbr.clone();
  REQUIRE(dynamic_cast<KernelBackConstraint*>(copy.get()) != nullptr);
  CHECK(copy->name() == kbr.name());
  CHECK(copy->dims() == kbr.dims());
  CHECK(copy->params() == kbr.params());
  Eigen::MatrixXd X1 = Eigen::MatrixXd::Zero(10, 3), X2 = X1;
  kbr.map(X1);
  copy->map(X2);
  CHECK(X1 == X2);
  CHECK(copy->map_new(F.topRows(4)) == kbr.map_new(F.topRows(4)));
  const Eigen::VectorXd before = kbr.params();
  copy->set_params(Eigen::VectorXd::Zero(copy->num_params()));
  CHECK(kbr.params() == before);
  Eigen::MatrixXd X3 = Eigen::MatrixXd::Zero(10, 3);
  kbr.map(X3);
  CHECK(X3 == X1);
}
