// The own L-BFGS engine (lbfgs_eigen.h) on what only it does: tight minima of Rosenbrock and
// a badly scaled quadratic, the strong Wolfe conditions at every accepted step, a GP-LVM
// objective as low as NLopt's in the same evaluations, a non-finite gradient, the engine
// auto picks above NLopt's limit, and the model's record of the engine. The contract both
// engines share (segments, resume, signals, rejected points, failures) is tested on both in
// test_lbfgs.cpp and test_lbfgs_failures.cpp.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>

#include "model/latent_variable_model.h"
#include "optimise/lbfgs.h"
#include "optimise/train.h"
#include "optimise/wolfe_line_search.h"
#include "support/backends.h"
#include "support/paths.h"
#include "support/test_functions.h"
#include "support/time_limits.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::optimise;
using Catch::Matchers::Contains;

namespace {
using test::rosenbrock;
using test::rosenbrock_start;
LbfgsOptions eigen_engine(long iterations) {
  LbfgsOptions o;
  o.engine = LbfgsEngine::Eigen;
  o.max_iterations = iterations;
  o.stop_on_signal = false;
  return o;
}
// Every accepted step checked against the strong Wolfe conditions, in the engine's own units.
struct WolfeRecord {
  long steps = 0, violations = 0;
  Callbacks callbacks() {
    Callbacks cb;
    cb.step = [this](const LineSearchStep& s) {
      ++steps;
      const bool decrease = s.phi <= s.phi0 + kWolfeC1 * s.alpha * s.dphi0;
      const bool curvature = std::abs(s.dphi) <= kWolfeC2 * std::abs(s.dphi0);
      if (!(decrease && curvature && s.dphi0 < 0 && s.alpha > 0)) ++violations;
    };
    return cb;
  }
};
}  // namespace

TEST_CASE("the own engine minimises Rosenbrock (n = 2 and 100) to round-off", "[optimise][eigen]") {
  const Eigen::Index n = GENERATE(2, 100);
  Eigen::VectorXd x = rosenbrock_start(n);
  LbfgsOptions o = eigen_engine(5000);
  o.ftol_rel = 1e-15;
  WolfeRecord wolfe;
  const Summary s = minimise_lbfgs(rosenbrock, x, o, wolfe.callbacks());
  INFO("n = " << n << ": " << s.brief_report());
  CHECK(s.engine == LbfgsEngine::Eigen);
  CHECK((s.kind == Termination::Converged || s.termination == "LINE_SEARCH_FAILED"));
  CHECK(s.final_objective < 1e-20);
  CHECK((x.array() - 1).abs().maxCoeff() < 1e-9);
  Eigen::VectorXd g;
  rosenbrock(x, g);
  CHECK(g.norm() < 1e-8);
  CHECK(s.iterations < (n == 2 ? 100 : 1000));  // L-BFGS's pace, not steepest descent's
  CHECK(wolfe.steps > 10);
  CHECK(wolfe.violations == 0);
}

TEST_CASE("the own engine minimises a quadratic scaled over four decades", "[optimise][eigen]") {
  // Curvatures 1 to 1e4, log-spaced over 20 coordinates: NLopt takes 712 evaluations to
  // |x - 1| 1e-9 here, the own engine 1220 to an exact zero gradient (measured). At six
  // decades neither gets below 1e-4 in 3000 with 10 pairs of memory.
  const Eigen::Index n = 20;
  const Eigen::ArrayXd c = Eigen::pow(10.0, Eigen::ArrayXd::LinSpaced(n, 0, 4));
  const auto quadratic = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = (2 * c * (x.array() - 1)).matrix();
    return (c * (x.array() - 1).square()).sum();
  };
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd g;
  const double f0 = quadratic(x, g);
  LbfgsOptions o = eigen_engine(3000);
  o.ftol_rel = 1e-15;
  WolfeRecord wolfe;
  const Summary s = minimise_lbfgs(quadratic, x, o, wolfe.callbacks());
  CHECK(s.iterations < 2000);
  INFO(s.brief_report());
  CHECK(s.final_objective < 1e-18 * f0);
  CHECK(((x.array() - 1) * c.sqrt()).abs().maxCoeff() < 1e-8);  // each coordinate to its own scale
  CHECK(wolfe.violations == 0);
}

TEST_CASE("the strong Wolfe line search brackets, zooms and backs off from values it cannot have",
          "[optimise][eigen]") {
  // phi(a) = (a - 3)^2 from phi'(0) = -6: a first trial of 0.01 must expand, one of 100 zoom.
  long calls = 0;
  const LinePhi parabola = [&](double a, double& d) {
    ++calls;
    d = 2 * (a - 3);
    return (a - 3) * (a - 3);
  };
  for (const double a0 : {0.01, 100.0}) {
    calls = 0;
    const LineSearch r = strong_wolfe_search(parabola, 9, -6, a0, 0, 50, {});
    INFO("first trial " << a0);
    REQUIRE(r.outcome == LineSearch::Outcome::Accepted);
    CHECK(r.phi <= 9 + kWolfeC1 * r.alpha * -6);
    CHECK(std::abs(r.dphi) <= kWolfeC2 * 6);
    CHECK(r.evaluations == calls);
    CHECK(calls < 10);
  }
  // +inf beyond a = 5 (a point the objective rejects): cut back by 10 at a time, within a few.
  const LinePhi walled = [&](double a, double& d) {
    d = 2 * (a - 3);
    return a > 5 ? HUGE_VAL : (a - 3) * (a - 3);
  };
  const LineSearch w = strong_wolfe_search(walled, 9, -6, 1e6, 0, 50, {});
  CHECK(w.outcome == LineSearch::Outcome::Accepted);
  CHECK(w.evaluations < 12);
  // A budget, a stop, and no descent are said, not run past.
  CHECK(strong_wolfe_search(walled, 9, -6, 1e6, 0, 2, {}).outcome == LineSearch::Outcome::Budget);
  CHECK(strong_wolfe_search(parabola, 9, -6, 1, 0, 50, [] { return true; }).outcome == LineSearch::Outcome::Stopped);
  CHECK_THROWS_WITH(strong_wolfe_search(parabola, 9, 6, 1, 0, 50, {}), Contains("not a descent direction"));
  // A "gradient" that points uphill: no strong Wolfe point; the bracket shrinks to nothing.
  const LinePhi uphill = [](double a, double& d) {
    d = -1;
    return 1 + a;
  };
  const LineSearch u = strong_wolfe_search(uphill, 1, -1, 1, 1e-12, 200, {});
  CHECK(u.outcome == LineSearch::Outcome::Failed);
  CHECK(u.evaluations < 20);
}

TEST_CASE("a non-finite gradient ends the own engine's run as a NumericalError", "[optimise][eigen]") {
  // At the start: nothing to back off to.
  Eigen::VectorXd x = Eigen::Vector2d(1, 2);
  const auto nan_gradient = [](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    g = 2 * xx;
    g[1] = std::numeric_limits<double>::quiet_NaN();
    return xx.squaredNorm();
  };
  const Summary s = minimise_lbfgs(nan_gradient, x, eigen_engine(50));
  CHECK(s.kind == Termination::NumericalError);
  CHECK(s.termination == "NUMERICAL_ERROR");
  CHECK_THAT(s.message, Contains("gradient entry 1 is nan at iteration 1"));
  CHECK(x == Eigen::Vector2d(1, 2));
  // From the third evaluation on, after a first step that was accepted (|x|^2 from (3, 4):
  // the unit-length steepest-descent step meets the Wolfe conditions): the trial points are
  // backed off from, then the fresh run from the best point meets it at its start.
  int calls = 0;
  const auto turns_inf = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    g = 2 * xx;
    if (++calls >= 3) g[0] = std::numeric_limits<double>::infinity();
    return xx.squaredNorm();
  };
  Eigen::VectorXd y = Eigen::Vector2d(3, 4);
  const Summary t = minimise_lbfgs(turns_inf, y, eigen_engine(200));
  INFO(t.brief_report());
  CHECK(t.kind == Termination::NumericalError);
  CHECK_THAT(t.message, Contains("gradient entry 0 is inf"));
  CHECK(y.allFinite());
  CHECK(t.final_objective == Approx(16));  // the accepted step's point, (2.4, 3.2), kept
}

TEST_CASE("above NLopt's limit auto takes the own engine, saying so, and a 2.2M-parameter quadratic trains "
          "in seconds",
          "[optimise][eigen]") {
  const Eigen::Index n = 2200000;
  REQUIRE(n > kMaxLbfgsParameters);
  const auto separable = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const Eigen::ArrayXd c = 1.0 + Eigen::ArrayXd::LinSpaced(x.size(), 0, 9);
    g = (2 * c * (x.array() - 0.5)).matrix();
    return (c * (x.array() - 0.5).square()).sum();
  };
  LbfgsOptions o;
  o.max_iterations = 40;
  o.memory = 5;
  o.stop_on_signal = false;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd g;
  const double f0 = separable(x, g);
  o.engine = LbfgsEngine::Nlopt;
  CHECK_THROWS_WITH(minimise_lbfgs(separable, x, o), Contains("exceed the " + std::to_string(kMaxLbfgsParameters)));
  o.engine = LbfgsEngine::Auto;
  const auto t0 = std::chrono::steady_clock::now();
  const Summary s = minimise_lbfgs(separable, x, o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(s.brief_report() << " (" << seconds << " s)");
  CHECK(s.engine == LbfgsEngine::Eigen);
  CHECK_THAT(s.message, Contains("own engine (eigen): 2200000 parameters are more than NLopt's"));
  CHECK(s.kind != Termination::Stalled);
  CHECK(s.final_objective < 1e-8 * f0);
  CHECK(seconds < test::time_limit(20));
}

namespace {
// A small GP-LVM: 60 points of a loop mapped to D = 8, q = 2, 15 inducing points.
model::LatentVariableModel loop_model() {
  std::srand(11);
  const Eigen::Index N = 60, D = 8;
  const Eigen::MatrixXd W = Eigen::MatrixXd::Random(2, D) * 2;
  Eigen::MatrixXd Y(N, D);
  for (Eigen::Index i = 0; i < N; ++i) {
    const double t = 2 * M_PI * i / N;
    Y.row(i) = (Eigen::RowVector2d(std::cos(t), std::sin(t)) * W).array().sin().matrix() +
               0.05 * Eigen::RowVectorXd::Random(D);
  }
  Y.rowwise() -= Y.colwise().mean();
  model::ModelConfig c;
  c.latent_dim = 2;
  c.inducing = 15;
  c.mapping.beta = 100;
  return model::LatentVariableModel(test::cpu_backend(), c, Y, {});
}
}  // namespace

TEST_CASE("on a GP-LVM the own engine reaches NLopt's objective in the same evaluations, by Wolfe steps",
          "[optimise][eigen]") {
  const long evaluations = 300;
  double reached[2] = {0, 0};
  for (const LbfgsEngine engine : {LbfgsEngine::Nlopt, LbfgsEngine::Eigen}) {
    model::LatentVariableModel m = loop_model();
    TrainOptions o;
    o.lbfgs.engine = engine;
    o.lbfgs.max_iterations = evaluations;
    o.lbfgs.stop_on_signal = false;
    const Summary s = train(m, o);
    INFO(to_string(engine) << ": " << s.brief_report());
    CHECK(s.engine == engine);
    CHECK_FALSE(s.objective_failed());
    CHECK(m.training.optimiser == to_string(engine));  // the model records the engine
    reached[engine == LbfgsEngine::Eigen] = s.final_objective;
  }
  INFO("NLopt " << reached[0] << ", own engine " << reached[1]);
  // Lower is better: within 1% of NLopt's magnitude above it, or below it.
  CHECK(reached[1] <= reached[0] + 0.01 * std::abs(reached[0]));
  // The Wolfe conditions at every step of the GP-LVM run (the model's objective, scaled by 1 / (N D)).
  model::LatentVariableModel m = loop_model();
  const double scale = 1.0 / static_cast<double>(m.Y().size());
  Eigen::VectorXd theta = m.params();
  LbfgsOptions o = eigen_engine(150);
  o.objective_scale = scale;
  WolfeRecord wolfe;
  minimise_lbfgs([&](const Eigen::VectorXd& t, Eigen::VectorXd& g) { return m.objective(t, &g); }, theta, o,
                 wolfe.callbacks());
  CHECK(wolfe.steps > 50);
  CHECK(wolfe.violations == 0);
}

TEST_CASE("a model resumed with the other engine trains on and says so", "[optimise][eigen][resume]") {
  const auto dir = test::temp_dir("engine_resume");
  const std::string path = (dir / "m.tclvm").string();
  model::LatentVariableModel m = loop_model();
  TrainOptions o;
  o.lbfgs.engine = LbfgsEngine::Nlopt;
  o.lbfgs.max_iterations = 20;
  o.lbfgs.stop_on_signal = false;
  const Summary first = train(m, o);
  CHECK(first.message.find("resumed") == std::string::npos);
  m.save(path);
  auto loaded = model::LatentVariableModel::load(test::cpu_backend(), path);
  CHECK(loaded->training.optimiser == "nlopt");
  o.lbfgs.engine = LbfgsEngine::Eigen;
  o.lbfgs.max_iterations = 40;
  const Summary rest = train(*loaded, o);
  INFO(rest.brief_report());
  CHECK(rest.iterations == 40);
  CHECK_THAT(rest.message, Contains("resumed with the eigen L-BFGS engine where nlopt made the first 20 iterations"));
  CHECK(rest.final_objective <= first.final_objective);
  loaded->save(path);
  CHECK(model::LatentVariableModel::load(test::cpu_backend(), path)->training.optimiser == "eigen");
  // The same engine again: nothing to say.
  o.lbfgs.max_iterations = 50;
  CHECK(train(*loaded, o).message.find("resumed") == std::string::npos);
}
