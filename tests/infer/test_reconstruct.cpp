// Missing-data reconstruction on a GP whose posterior is computed here by hand: the frame
// and dynamics likelihood gradients, and both procedures recovering hidden columns.
#include <catch2/catch.hpp>

#include <random>

#include "covariance/rbf.h"
#include "infer/reconstruct.h"
#include "infer/reconstruct_fixture.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::infer;

using test::circle;
using test::exact_state;
using test::poses;

TEST_CASE("frame and dynamics likelihood gradients match finite differences", "[infer][reconstruct][gradient]") {
  covariance::Rbf k(2, 2.0, 1.0);
  const Eigen::MatrixXd Xtr = circle(20, 0);
  Predictive mapping(k, exact_state(k, Xtr, poses(Xtr), 1e-3));
  const Eigen::MatrixXd Xd = Xtr.topRows(19);
  const Eigen::MatrixXd Dd = Xtr.bottomRows(19) - Xd;
  Predictive dyn(k, exact_state(k, Xd, Dd, 1e-3));
  const Eigen::MatrixXd Yt = poses(circle(8, 0.3));
  const Observed obs = Observed::missing_columns(8, 6, {1, 4}, 3);
  const DynamicsPredictive dp{&dyn, 1e-2, true};
  const auto f = test::latent_objective(
      8, 2,
      [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) {
        return frame_negative_log_likelihood(mapping, 1e-2, X, Yt, obs, dX);
      },
      [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) { return dynamics_negative_log_likelihood(dp, X, dX); });
  const Eigen::MatrixXd X0 = circle(8, 0.5) * 0.9;
  const auto r = check_gradient(f, X0.reshaped());
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("a computed predictive variance below zero is floored, not refused", "[infer][reconstruct][gradient]") {
  // A nearly noiseless dynamics (noise 1e-6): k(x, x) - k Q k cancels, and a posterior
  // whose Q is 1 % too large (rounding, on a bigger scale) gives variances of -1e-2 at the
  // training inputs. The exact variance is >= 0: floored at zero, the likelihood and its
  // gradient stay defined.
  covariance::Rbf k(2, 2.0, 1.0);
  const Eigen::MatrixXd Xtr = circle(20, 0);
  const Eigen::MatrixXd Xd = Xtr.topRows(19);
  PredictiveState st = exact_state(k, Xd, Xtr.bottomRows(19) - Xd, 1e-3);
  st.Q *= 1.01;
  Predictive dyn(k, st);
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  dyn.predict(Xd.topRows(6), mean, var);
  REQUIRE(var.maxCoeff() < -1e-3);  // the case the floor is for
  const DynamicsPredictive dp{&dyn, 1e-6, true};
  const auto f = test::latent_objective(
      6, 2, [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) { return dynamics_negative_log_likelihood(dp, X, dX); });
  Eigen::VectorXd g;
  CHECK(std::isfinite(f(Xd.topRows(6).reshaped(), &g)));
  // Every step's variance is the floor (the noise): the gradient is the mean's alone.
  const auto r = check_gradient(f, Xd.topRows(6).reshaped());
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("point and sequence reconstruction recover hidden columns", "[infer][reconstruct]") {
  covariance::Rbf k(2, 2.0, 1.0);
  const Eigen::MatrixXd Xtr = circle(40, 0);
  const Eigen::MatrixXd Ytr = poses(Xtr);
  Predictive mapping(k, exact_state(k, Xtr, Ytr, 1e-4));
  const Eigen::MatrixXd Xd = Xtr.topRows(39);
  Predictive dyn(k, exact_state(k, Xd, Xtr.bottomRows(39) - Xd, 1e-4));
  // A test sequence between the training points, columns 0 and 4 hidden from frame 5 on.
  const Index T = 12;
  const Eigen::MatrixXd Xtrue = circle(40, 0.5).topRows(T);
  const Eigen::MatrixXd Ytrue = poses(Xtrue);
  const std::vector<Index> hidden = {0, 4};
  const Observed obs = Observed::missing_columns(T, 6, hidden, 5);
  Eigen::MatrixXd Y = Ytrue;
  for (Index t = 5; t < T; ++t)
    for (Index c : hidden) Y(t, c) = 1e6;  // must never be read
  ReconstructionOptions o;
  o.noise_variance = 1e-4;
  // Candidates: every 4th training point, as inducing inputs would be.
  Eigen::MatrixXd cand(10, 2);
  for (Index j = 0; j < 10; ++j) cand.row(j) = Xtr.row(4 * j);
  const Reconstruction point = reconstruct_points(mapping, Y, obs, cand, o);
  double err = 0, spread = 0;
  for (Index t = 5; t < T; ++t)
    for (Index c : hidden) {
      err += std::pow(point.Y(t, c) - Ytrue(t, c), 2);
      spread += std::pow(Ytr.col(c).mean() - Ytrue(t, c), 2);
    }
  CHECK(std::sqrt(err / spread) < 0.05);
  CHECK((point.Y.topRows(5) - Ytrue.topRows(5)).norm() == 0.0);  // present entries kept
  const Reconstruction seq = reconstruct_sequence(mapping, {&dyn, 1e-4, true}, Y, obs, point.X, o);
  double err_seq = 0;
  for (Index t = 5; t < T; ++t)
    for (Index c : hidden) err_seq += std::pow(seq.Y(t, c) - Ytrue(t, c), 2);
  CHECK(std::sqrt(err_seq / spread) < 0.05);
  CHECK(seq.Y.allFinite());
}

TEST_CASE("reconstruction rejects bad shapes", "[infer][reconstruct][errors]") {
  covariance::Rbf k(2);
  const Eigen::MatrixXd Xtr = circle(10, 0);
  Predictive mapping(k, exact_state(k, Xtr, poses(Xtr), 1e-3));
  const Observed obs = Observed::missing_columns(3, 6, {2}, 1);
  CHECK_THROWS_WITH(Observed::missing_columns(3, 6, {7}, 1), Catch::Contains("column 7"));
  CHECK_THROWS_WITH(reconstruct_points(mapping, Eigen::MatrixXd::Zero(3, 6), obs, Eigen::MatrixXd::Zero(2, 3), {}),
                    Catch::Contains("candidates are 2x3"));
  CHECK_THROWS_WITH(frame_negative_log_likelihood(mapping, 1e-3, Eigen::MatrixXd::Zero(2, 2),
                                                  Eigen::MatrixXd::Zero(3, 6), obs, nullptr),
                    Catch::Contains("X has 2 rows"));
}
