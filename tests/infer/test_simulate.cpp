// Simulation from a mixture of two activities' dynamics: a fast wide cycle turning into a
// slow narrow one.
#include <catch2/catch.hpp>

#include "covariance/rbf.h"
#include "infer/simulate.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::infer;

namespace {
// A cycle of radius r stepping by angle w, as training pairs (x[t], x[t+1] - x[t]).
PredictiveState cycle_dynamics(const covariance::Covariance& k, double r, double w, Index n) {
  Eigen::MatrixXd X(n, 2), D(n, 2);
  for (Index i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    X.row(i) << r * std::cos(a), r * std::sin(a);
    D.row(i) << r * std::cos(a + w) - X(i, 0), r * std::sin(a + w) - X(i, 1);
  }
  compute::CpuBackend cpu;
  auto Xd = cpu.upload(X);
  auto K = cpu.allocate(n, n);
  k.cross(cpu, Xd, Xd, K);
  Eigen::MatrixXd C = cpu.download(K);
  C.diagonal().array() += 1e-6;
  const Eigen::MatrixXd Ci = C.inverse();
  return {X, Ci * D, Ci};
}
}  // namespace

TEST_CASE("transition schedule ramps from one activity to another", "[infer][simulate]") {
  const Eigen::MatrixXd w = transition_schedule(10, 2, 0, 1, 3, 4);
  CHECK(w(0, 0) == 1.0);
  CHECK(w(5, 1) == Approx(0.5));
  CHECK(w(9, 1) == 1.0);
  CHECK((w.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-15);
  CHECK_THROWS_WITH(transition_schedule(10, 2, 0, 2, 3, 4), Catch::Contains("activities in [0, 2)"));
  // A partial transition holds a blend of the two after the ramp.
  const Eigen::MatrixXd blend = transition_schedule(10, 2, 0, 1, 3, 4, 0.25);
  CHECK(blend(9, 1) == Approx(0.25));
  CHECK(blend(9, 0) == Approx(0.75));
  CHECK(blend(5, 1) == Approx(0.125));
  CHECK_THROWS_WITH(transition_schedule(10, 2, 0, 1, 3, 4, 1.5), Catch::Contains("need [0, 1]"));
}

TEST_CASE("a simulated run turns into a walk", "[infer][simulate]") {
  covariance::Rbf k(2, 1.0, 1.0);
  Predictive run(k, cycle_dynamics(k, 1.5, 0.5, 40)), walk(k, cycle_dynamics(k, 1.0, 0.2, 40));
  const std::vector<DynamicsPredictive> acts = {{&run, 1e-6, true}, {&walk, 1e-6, true}};
  const Eigen::MatrixXd w = transition_schedule(150, 2, 0, 1, 30, 40);
  const Eigen::MatrixXd X = simulate_latent(acts, Eigen::RowVector2d(1.5, 0), w);
  REQUIRE(X.rows() == 151);
  // Running: on the wide cycle, about 0.5 rad a step; walking at the end: narrow, 0.2 rad.
  CHECK(X.row(10).norm() == Approx(1.5).epsilon(0.05));
  CHECK(X.row(150).norm() == Approx(1.0).epsilon(0.05));
  auto step_angle = [&](Index t) {
    return std::abs(std::remainder(std::atan2(X(t + 1, 1), X(t + 1, 0)) - std::atan2(X(t, 1), X(t, 0)), 2 * M_PI));
  };
  CHECK(step_angle(10) == Approx(0.5).epsilon(0.1));
  CHECK(step_angle(140) == Approx(0.2).epsilon(0.1));
  // Sampling is reproducible for a seed and differs from the mean path.
  SimulationOptions o;
  o.sample = true;
  const Eigen::MatrixXd S1 = simulate_latent(acts, Eigen::RowVector2d(1.5, 0), w, o);
  const Eigen::MatrixXd S2 = simulate_latent(acts, Eigen::RowVector2d(1.5, 0), w, o);
  CHECK(S1 == S2);
  CHECK((S1 - X).norm() > 0);
}

namespace {
// The first sampled step from x0 under n different seeds: n x q draws of x[1].
Eigen::MatrixXd first_steps(const std::vector<DynamicsPredictive>& acts, const Eigen::RowVectorXd& x0,
                            const Eigen::RowVectorXd& weights, int n) {
  Eigen::MatrixXd draws(n, x0.size());
  SimulationOptions o;
  o.sample = true;
  for (int s = 0; s < n; ++s) {
    o.seed = static_cast<unsigned>(s + 1);
    draws.row(s) = simulate_latent(acts, x0, weights, o).row(1);
  }
  return draws;
}

// The spread of sampled steps is the predictive variance: var_a(x0) of the dynamics GP plus
// its noise, mixed with the weights (simulate.h). Returns the pooled sample variance of the
// draws about `mean` over all coordinates, which are independent with that variance.
double pooled_variance(const Eigen::MatrixXd& draws, const Eigen::RowVectorXd& mean) {
  return (draws.rowwise() - mean).squaredNorm() / static_cast<double>(draws.size());
}
}  // namespace

TEST_CASE("sampled steps spread with the predictive variance plus the dynamics noise", "[infer][simulate][sample]") {
  covariance::Rbf k(2, 1.0, 1.0);
  Predictive run(k, cycle_dynamics(k, 1.5, 0.5, 40)), walk(k, cycle_dynamics(k, 1.0, 0.2, 40));
  const int n = 4000;  // 8000 coordinates: the sample variance is within 1.6 % (1 sd) of the truth
  const double tol = 0.08;
  auto predicted = [](const Predictive& p, const Eigen::RowVectorXd& x) {
    Eigen::MatrixXd m;
    Eigen::VectorXd v;
    p.predict(x, m, v);
    return std::pair<Eigen::RowVectorXd, double>(m.row(0) + x, v[0]);  // difference model
  };
  SECTION("on the training cycle the dynamics noise dominates: leaving it out shrinks the spread") {
    const Eigen::RowVector2d x0(1.5, 0);
    const auto [mean, var] = predicted(run, x0);
    REQUIRE(var < 1e-3);  // the GP itself is sure here
    const std::vector<DynamicsPredictive> acts = {{&run, 0.01, true}};
    const Eigen::MatrixXd d = first_steps(acts, x0, Eigen::RowVectorXd::Ones(1), n);
    CHECK(pooled_variance(d, mean) == Approx(var + 0.01).epsilon(tol));
    // Unbiased: the draws centre on the mean step (4 standard errors).
    CHECK((d.colwise().mean() - mean).cwiseAbs().maxCoeff() < 4 * std::sqrt((var + 0.01) / n));
  }
  SECTION("far from the data the GP's own variance dominates: leaving it out shrinks the spread") {
    const Eigen::RowVector2d x0(4, -3);
    const auto [mean, var] = predicted(run, x0);
    REQUIRE(var > 0.9);  // back to the prior variance of the RBF, 1
    const std::vector<DynamicsPredictive> acts = {{&run, 1e-6, true}};
    const Eigen::MatrixXd d = first_steps(acts, x0, Eigen::RowVectorXd::Ones(1), n);
    CHECK(pooled_variance(d, mean) == Approx(var + 1e-6).epsilon(tol));
  }
  SECTION("a mixture mixes the activities' variances with the weights") {
    // Between the two cycles; each activity with its own noise.
    const Eigen::RowVector2d x0(1.2, 0.3);
    const auto [mr, vr] = predicted(run, x0);
    const auto [mw, vw] = predicted(walk, x0);
    const std::vector<DynamicsPredictive> acts = {{&run, 0.06, true}, {&walk, 0.001, true}};
    const Eigen::RowVector2d w(0.3, 0.7);
    const Eigen::MatrixXd d = first_steps(acts, x0, w, n);
    const Eigen::RowVectorXd mean = 0.3 * mr + 0.7 * mw;
    const double var = 0.3 * (vr + 0.06) + 0.7 * (vw + 0.001);
    CHECK(pooled_variance(d, mean) == Approx(var).epsilon(tol));
    // Not the variance of either activity alone, nor their unweighted sum.
    CHECK(std::abs(var - (vr + 0.06)) > 3 * tol * var);
    CHECK(std::abs(var - (vw + 0.001)) > 3 * tol * var);
  }
}
