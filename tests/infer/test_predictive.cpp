// Predictive mean and variance at new latent points, and their gradient.
#include <catch2/catch.hpp>

#include "support/random.h"

#include <memory>
#include <random>

#include "covariance/bias.h"
#include "covariance/linear.h"
#include "covariance/rbf.h"
#include "covariance/composite.h"
#include "infer/predictive.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::infer;

namespace {
Eigen::MatrixXd random_matrix(Eigen::Index r, Eigen::Index c, unsigned seed) {
  return tclvm::test::gaussian_matrix(r, c, seed);
}
PredictiveState random_state(Index M, Index q, Index D) {
  PredictiveState s;
  s.inputs = random_matrix(M, q, 1);
  s.weights = random_matrix(M, D, 2);
  const Eigen::MatrixXd A = random_matrix(M, M, 3);
  s.Q = 0.1 * A * A.transpose();
  return s;
}
}  // namespace

TEST_CASE("predictive mean and variance follow their formulas", "[infer][predictive]") {
  covariance::Rbf k(2, 0.7, 1.3);
  const auto s = random_state(6, 2, 3);
  Predictive p(k, s);
  const Eigen::MatrixXd Xs = random_matrix(4, 2, 4);
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  p.predict(Xs, mean, var);
  for (Index i = 0; i < 4; ++i) {
    Eigen::RowVectorXd kx(6);
    for (Index j = 0; j < 6; ++j) kx[j] = 1.3 * std::exp(-0.35 * (Xs.row(i) - s.inputs.row(j)).squaredNorm());
    CHECK((mean.row(i) - kx * s.weights).norm() < 1e-12);
    CHECK(var[i] == Approx(1.3 - kx * s.Q * kx.transpose()).epsilon(1e-12));
  }
}

TEST_CASE("predictive gradient matches finite differences", "[infer][predictive][gradient]") {
  // A kernel whose diagonal depends on x (linear), so the diagonal gradient is exercised.
  covariance::Rbf rbf(3, 0.5, 1.0);
  covariance::Linear lin(3, 0.3);
  covariance::Bias bias(3, 0.2);
  const auto k = covariance::make_sum({&rbf, &lin, &bias});
  Predictive p(*k, random_state(7, 3, 4));
  const Eigen::MatrixXd target = random_matrix(2, 4, 5);
  const Eigen::VectorXd vw = random_matrix(2, 1, 6).col(0);
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const Eigen::MatrixXd Xs = x.reshaped(2, 3);
    Eigen::MatrixXd mean;
    Eigen::VectorXd var;
    p.predict(Xs, mean, var);
    if (g) *g = p.gradient(Xs, mean - target, vw).reshaped();
    return 0.5 * (mean - target).squaredNorm() + vw.dot(var);
  };
  const auto r = check_gradient(f, random_matrix(6, 1, 7).col(0));
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("predictive rejects inconsistent shapes", "[infer][predictive][errors]") {
  covariance::Rbf k(2);
  auto s = random_state(5, 2, 3);
  s.Q = Eigen::MatrixXd::Zero(4, 4);
  CHECK_THROWS_WITH(Predictive(k, s), Catch::Contains("Q is 4x4"));
  Predictive p(k, random_state(5, 2, 3));
  Eigen::MatrixXd m;
  Eigen::VectorXd v;
  CHECK_THROWS_WITH(p.predict(Eigen::MatrixXd::Zero(1, 3), m, v), Catch::Contains("3 columns"));
}

// The copy (what std::vector<Predictive> of the dynamics posteriors may make) has a kernel
// and a latent-input matrix of its own: it predicts bit for bit as the original once the
// original and the kernel it was built from are gone (a member-wise copy would keep the
// original's backend in its inputs).
TEST_CASE("a copied predictive predicts as the original after the original is gone", "[infer][predictive]") {
  const Eigen::MatrixXd Xs = random_matrix(5, 2, 7);
  const Eigen::MatrixXd dmean = random_matrix(5, 3, 8);
  const Eigen::VectorXd dvar = random_matrix(5, 1, 9).col(0);
  std::unique_ptr<Predictive> original;
  {
    covariance::Rbf k(2, 0.9, 1.1);
    original = std::make_unique<Predictive>(k, random_state(6, 2, 3));
  }
  Eigen::MatrixXd mean0, cov0, jmean0;
  Eigen::VectorXd var0;
  original->predict(Xs, mean0, var0);
  original->predict_joint(Xs, jmean0, cov0);
  const Eigen::MatrixXd grad0 = original->gradient(Xs, dmean, dvar);
  const Predictive copy(*original);
  original.reset();
  Eigen::MatrixXd mean, cov, jmean;
  Eigen::VectorXd var;
  copy.predict(Xs, mean, var);
  copy.predict_joint(Xs, jmean, cov);
  CHECK(mean == mean0);
  CHECK(var == var0);
  CHECK(jmean == jmean0);
  CHECK(cov == cov0);
  CHECK(copy.gradient(Xs, dmean, dvar) == grad0);
  CHECK(copy.state().Q == random_state(6, 2, 3).Q);
}

TEST_CASE("a predictive with output scales multiplies each mean column and keeps the variance", "[infer][predictive]") {
  covariance::Rbf k(2, 0.7, 1.3);
  const Predictive p(k, random_state(6, 2, 3));
  const Eigen::RowVectorXd c = (Eigen::RowVectorXd(3) << 2.0, 0.5, -1.5).finished();
  const Predictive scaled = p.with_output_scales(c);
  const Eigen::MatrixXd Xs = random_matrix(4, 2, 4);
  Eigen::MatrixXd mean, mean_c, cov, cov_c;
  Eigen::VectorXd var, var_c;
  p.predict(Xs, mean, var);
  scaled.predict(Xs, mean_c, var_c);
  CHECK((mean_c - mean * c.asDiagonal()).norm() < 1e-12 * mean.norm());
  CHECK((var_c - var).norm() < 1e-14 * var.norm());
  p.predict_joint(Xs, mean, cov);
  scaled.predict_joint(Xs, mean_c, cov_c);
  CHECK((cov_c - cov).norm() < 1e-14 * cov.norm());
  // The gradient of a loss of the scaled mean is the original's with dmean scaled alike.
  const Eigen::MatrixXd dmean = random_matrix(4, 3, 5);
  const Eigen::VectorXd dvar = random_matrix(4, 1, 6);
  CHECK((scaled.gradient(Xs, dmean, dvar) - p.gradient(Xs, dmean * c.asDiagonal(), dvar)).norm() < 1e-10);
  CHECK_THROWS_WITH(p.with_output_scales(Eigen::RowVectorXd::Ones(2)), "predictive: 2 output scales for 3 outputs");
  CHECK_THROWS_WITH(p.with_output_scales(Eigen::RowVectorXd::Constant(3, NAN)), "predictive: an output scale is not finite");
}
