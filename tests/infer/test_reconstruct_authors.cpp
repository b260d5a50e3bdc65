// The authors' sequence reconstruction (joint posterior covariance of the test points plus
// the dynamics' sequence likelihood), the choice of dynamics, and -- for every procedure --
// that the optimisation itself does the work: from a poor start the objective falls, the
// latent points move and the error of the removed values falls.
#include <catch2/catch.hpp>

#include <random>

#include "covariance/rbf.h"
#include "infer/dynamics_choice.h"
#include "infer/reconstruct.h"
#include "infer/reconstruct_fixture.h"
#include "infer/sequence_likelihood.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::infer;
using test::circle;
using test::exact_state;
using test::poses;

TEST_CASE("joint posterior: its diagonal is the per-point variance, its gradient matches finite differences",
          "[infer][predictive][gradient]") {
  covariance::Rbf k(2, 2.0, 1.5);
  const Eigen::MatrixXd Xtr = circle(15, 0);
  const Predictive p(k, exact_state(k, Xtr, poses(Xtr), 1e-2));
  const Eigen::MatrixXd Xs = circle(5, 0.3) * 0.8;
  Eigen::MatrixXd mean, cov, mean1;
  Eigen::VectorXd var;
  p.predict_joint(Xs, mean, cov);
  p.predict(Xs, mean1, var);
  CHECK((mean - mean1).norm() < 1e-12);
  CHECK((cov.diagonal() - var).norm() < 1e-12);
  CHECK((cov - cov.transpose()).norm() == 0.0);
  CHECK(cov.cwiseAbs().sum() - cov.diagonal().cwiseAbs().sum() > 1e-3);  // the points are correlated
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(5, 6, [&] { return n01(rng); });
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(5, 5, [&] { return n01(rng); });
  const auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const Eigen::MatrixXd X = x.reshaped(5, 2);
    Eigen::MatrixXd m, c;
    p.predict_joint(X, m, c);
    if (g) *g = p.joint_gradient(X, A, B).reshaped();  // B not symmetric: its symmetric part counts
    return A.cwiseProduct(m).sum() + B.cwiseProduct(c).sum();
  };
  const auto r = check_gradient(f, Xs.reshaped());
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("sequence likelihoods: gradients match finite differences, one frame is the frame likelihood",
          "[infer][reconstruct][gradient]") {
  covariance::Rbf k(2, 2.0, 1.0);
  const Eigen::MatrixXd Xtr = circle(20, 0);
  const Predictive mapping(k, exact_state(k, Xtr, poses(Xtr), 1e-3));
  const Predictive dyn(k, test::difference_dynamics(k, Xtr, 1e-3));
  const Eigen::MatrixXd Yt = poses(circle(8, 0.3));
  const Observed obs = Observed::missing_columns(8, 6, {1, 4}, 3);
  for (const bool difference : {true, false}) {
    const DynamicsPredictive dp{&dyn, 1e-2, difference};
    const auto f = test::latent_objective(
        8, 2,
        [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) {
          return sequence_negative_log_likelihood(mapping, 1e-2, X, Yt, obs, dX);
        },
        [&](const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) {
          return dynamics_sequence_negative_log_likelihood(dp, X, dX);
        });
    const auto r = check_gradient(f, (circle(8, 0.5) * 0.9).reshaped());
    INFO("difference " << difference << "\n" << r.report());
    CHECK(r.ok);
  }
  // A single frame has no off-diagonal covariance: both densities agree.
  const Eigen::MatrixXd x1 = circle(8, 0.5).row(4), y1 = Yt.row(4);
  Observed one;
  one.mask = obs.mask.row(4);
  CHECK(sequence_negative_log_likelihood(mapping, 1e-2, x1, y1, one, nullptr) ==
        Approx(frame_negative_log_likelihood(mapping, 1e-2, x1, y1, one, nullptr)).epsilon(1e-12));
}

TEST_CASE("joint Gaussian: a covariance that is not positive definite is a clear error", "[infer][reconstruct][errors]") {
  const Eigen::MatrixXd C = -Eigen::MatrixXd::Identity(3, 3);
  const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> all =
      Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(3, 2, true);
  CHECK_THROWS_WITH(joint_gaussian_negative_log_likelihood(C, 0, Eigen::MatrixXd::Zero(3, 2), all, nullptr, nullptr,
                                                           "test"),
                    Catch::Contains("test covariance of 3 points") && Catch::Contains("not positive definite"));
  CHECK_THROWS_WITH(joint_gaussian_negative_log_likelihood(Eigen::MatrixXd::Identity(2, 2), 0,
                                                           Eigen::MatrixXd::Zero(3, 2), all, nullptr, nullptr, "test"),
                    Catch::Contains("covariance 2x2"));
}

namespace {
// A trained-looking setting: 40 training points on the circle, the dynamics of going round
// it, a test sequence between them with columns 0 and 4 hidden from frame 5 on.
struct Setting : test::CircleModel {
  Predictive backward{k, test::difference_dynamics(k, circle(40, 0, -1), 1e-4)};
  static constexpr Index T = 12;
  Eigen::MatrixXd Ytrue = poses(circle(40, 0.5).topRows(T));
  std::vector<Index> hidden{0, 4};
  Observed obs = Observed::missing_columns(T, 6, hidden, 5);
  Eigen::MatrixXd Y = obs.mask.select(Ytrue, Eigen::MatrixXd::Constant(T, 6, 1e6));  // must never be read
  // RMS error of the hidden entries over their spread in training.
  double relative_error(const Eigen::MatrixXd& Yhat) const {
    double err = 0, spread = 0;
    for (Index t = 5; t < T; ++t)
      for (Index c : hidden) {
        err += std::pow(Yhat(t, c) - Ytrue(t, c), 2);
        spread += std::pow(Ytr.col(c).mean() - Ytrue(t, c), 2);
      }
    return std::sqrt(err / spread);
  }
  Eigen::MatrixXd mean_at(const Eigen::MatrixXd& X) const {
    Eigen::MatrixXd m;
    Eigen::VectorXd v;
    mapping.predict(X, m, v);
    return m;
  }
  Eigen::MatrixXd every(Index step) const {
    Eigen::MatrixXd c(40 / step, 2);
    for (Index j = 0; j < c.rows(); ++j) c.row(j) = Xtr.row(step * j);
    return c;
  }
};
}  // namespace

TEST_CASE("the authors' procedure recovers hidden columns and keeps the present ones", "[infer][reconstruct]") {
  Setting s;
  ReconstructionOptions o;
  o.noise_variance = 1e-4;
  const Reconstruction r = reconstruct_authors(s.mapping, {&s.forward, 1e-4, true}, s.Y, s.obs, s.every(4), o);
  INFO("relative error " << s.relative_error(r.Y));
  CHECK(s.relative_error(r.Y) < 0.05);
  CHECK((r.Y.topRows(5) - s.Ytrue.topRows(5)).norm() == 0.0);
  CHECK(r.Y.allFinite());
}

TEST_CASE("the reconstruction's optimisation does its work from a poor start", "[infer][reconstruct]") {
  // Candidates every 10th training point (a quarter turn apart): the best candidate of each
  // frame is far from its true latent point, so only the optimisation can get close.
  Setting s;
  ReconstructionOptions o;
  o.noise_variance = 1e-4;
  const Eigen::MatrixXd cand = s.every(10);
  const Reconstruction per_frame = reconstruct_points(s.mapping, s.Y, s.obs, cand, o);
  const Reconstruction sequence = reconstruct_sequence(s.mapping, {&s.forward, 1e-4, true}, s.Y, s.obs,
                                                       best_candidates(s.mapping, 1e-4, s.Y, s.obs, cand, 1.0), o);
  const Reconstruction authors = reconstruct_authors(s.mapping, {&s.forward, 1e-4, true}, s.Y, s.obs, cand, o);
  for (const auto* r : {&per_frame, &sequence, &authors}) {
    const double start_error = s.relative_error(s.obs.mask.select(s.Y, s.mean_at(r->start)));
    INFO("objective " << r->initial_objective << " -> " << r->objective << ", error " << start_error << " -> "
                      << s.relative_error(r->Y) << ", moved " << (r->X - r->start).norm());
    CHECK(r->objective < r->initial_objective - 1.0);
    CHECK((r->X - r->start).norm() > 0.1);
    CHECK(start_error > 0.2);
    CHECK(s.relative_error(r->Y) < 0.5 * start_error);
  }
}

TEST_CASE("choose_dynamics picks the activity whose dynamics explain the complete frames", "[infer][reconstruct]") {
  Setting s;
  ReconstructionOptions o;
  o.noise_variance = 1e-4;
  // The test sequence goes round the circle forwards: the forward dynamics explain it.
  const DynamicsChoice forwards = choose_dynamics(s.mapping, {{&s.backward, 1e-4, true}, {&s.forward, 1e-4, true}},
                                                  s.Y, s.obs, s.every(4), o);
  INFO("objectives " << forwards.objective[0] << ", " << forwards.objective[1]);
  CHECK(forwards.chosen == 1);
  CHECK(forwards.frames == 5);
  CHECK(forwards.objective[0] > forwards.objective[1]);
  // Reversed in time, the backward dynamics do.
  const Eigen::MatrixXd Yrev = s.Y.colwise().reverse();
  Observed obs_rev;
  obs_rev.mask = s.obs.mask.colwise().reverse();
  CHECK(choose_dynamics(s.mapping, {{&s.backward, 1e-4, true}, {&s.forward, 1e-4, true}}, Yrev, obs_rev, s.every(4), o)
            .chosen == 0);
  // Fewer than two complete frames cannot tell them apart.
  const Observed none = Observed::missing_columns(Setting::T, 6, s.hidden, 1);
  CHECK_THROWS_WITH(choose_dynamics(s.mapping, {{&s.forward, 1e-4, true}}, s.Y, none, s.every(4), o),
                    Catch::Contains("1 complete frame"));
}

TEST_CASE("choose_dynamics by validation rehearses the hidden columns on the complete frames", "[infer][reconstruct]") {
  Setting s;
  ReconstructionOptions o;
  o.noise_variance = 1e-4;
  const std::vector<DynamicsPredictive> both{{&s.backward, 1e-4, true}, {&s.forward, 1e-4, true}};
  const DynamicsChoiceOptions by_validation{DynamicsCriterion::Validation, false};
  const DynamicsChoice forwards = choose_dynamics(s.mapping, both, s.Y, s.obs, s.every(4), o, by_validation);
  INFO("validation " << forwards.validation[0] << ", " << forwards.validation[1]);
  CHECK(forwards.criterion == DynamicsCriterion::Validation);
  CHECK(forwards.chosen == 1);
  CHECK(forwards.frames == 5);
  // 7 of the 12 frames are incomplete: that share of the 5 complete ones (3 of them) is hidden.
  CHECK(forwards.hidden_frames == 3);
  CHECK(forwards.validation.size() == 2);
  CHECK(forwards.evidence.empty());
  CHECK(forwards.validation[0] > 2 * forwards.validation[1]);
  CHECK(std::isfinite(forwards.validation[1]));  // the 1e6 of the removed entries were never read
  // Reversed in time, the backward dynamics reconstruct the rehearsal better.
  const Eigen::MatrixXd Yrev = s.Y.colwise().reverse();
  Observed obs_rev;
  obs_rev.mask = s.obs.mask.colwise().reverse();
  CHECK(choose_dynamics(s.mapping, both, Yrev, obs_rev, s.every(4), o, by_validation).chosen == 0);
  // The starts under each candidate's dynamics change the rehearsal, not the answer here.
  CHECK(choose_dynamics(s.mapping, both, s.Y, s.obs, s.every(4), o, {DynamicsCriterion::Validation, true}).chosen == 1);
  // Nothing missing: nothing to rehearse, so the evidence decides.
  Observed all;
  all.mask.setConstant(Setting::T, 6, true);
  const DynamicsChoice complete = choose_dynamics(s.mapping, both, s.Ytrue, all, s.every(4), o, by_validation);
  CHECK(complete.criterion == DynamicsCriterion::Evidence);
  CHECK(complete.evidence.size() == 2);
  CHECK(complete.chosen == 1);
}

TEST_CASE("dynamics choice: names, and the line that says what decided", "[infer][reconstruct]") {
  CHECK(to_string(DynamicsCriterion::Validation) == "validation");
  CHECK(parse_dynamics_criterion("evidence", "--dynamics-choice") == DynamicsCriterion::Evidence);
  CHECK_THROWS_WITH(parse_dynamics_criterion("likelihood", "--dynamics-choice"),
                    Catch::Contains("--dynamics-choice 'likelihood': accepted evidence, validation"));
  DynamicsChoice c;
  c.frames = 40;
  c.evidence = {817.7, 1117.0};
  c.objective = {790.5, 1100.25};
  CHECK(describe(c, {"walk", "run"}) ==
        "-log evidence of its 40 complete frames: walk 817.7 (optimum 790.5) run 1117 (optimum 1100.25)");
  c.criterion = DynamicsCriterion::Validation;
  c.hidden_frames = 9;
  c.validation = {0.25, 0.125};
  CHECK(describe(c, {"walk", "run"}) ==
        "RMS error of the columns hidden from the last 9 of its 40 complete frames: walk 0.25 run 0.125");
  CHECK_THROWS_WITH(describe(c, {"walk"}), Catch::Contains("1 activity name(s) for 2 candidate(s)"));
}
