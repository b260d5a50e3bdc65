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
