// The L-BFGS wrapper's failure paths (issue #18), on both engines: the line search giving up
// (NLopt's FAILURE or ROUNDOFF_LIMITED, the own engine's LINE_SEARCH_FAILED) with and
// without a restart, errors thrown by the objective at the
// start or of another kind than tclvm::Error, a gradient of the wrong size, and the
// arguments refused before NLopt runs. Each ends in a summary that says what happened,
// with the best point found left in x.
#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>

#include "optimise/lbfgs.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::optimise;
using Catch::Matchers::Contains;

namespace {
LbfgsOptions quiet(long iterations, LbfgsEngine engine = LbfgsEngine::Auto) {
  LbfgsOptions o;
  o.engine = engine;
  o.max_iterations = iterations;
  o.stop_on_signal = false;
  return o;
}
LbfgsEngine each_engine() { return GENERATE(LbfgsEngine::Nlopt, LbfgsEngine::Eigen); }
// An elongated quadratic (so that no single step lands on the minimum) with its true
// gradient where f >= 1, but below 1 a gradient pointing uphill: no step along it
// decreases f, so the line search must give up there.
double misleading(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  const Eigen::ArrayXd c = Eigen::ArrayXd::LinSpaced(x.size(), 1, 100);
  const double f = (c * x.array().square()).sum();
  g = (2 * c * x.array()).matrix();
  if (f < 1) g = -g;
  return f;
}
double f_of(const Eigen::VectorXd& x) {
  Eigen::VectorXd g;
  return misleading(x, g);
}
bool line_search_gave_up(const Summary& s) {
  if (s.engine == LbfgsEngine::Eigen) return s.termination == "LINE_SEARCH_FAILED" && s.kind == Termination::Stalled;
  return s.termination == "FAILURE" || s.termination == "ROUNDOFF_LIMITED";
}
}  // namespace

TEST_CASE("a line search that gives up after progress restarts from the best point, then stops saying why",
          "[optimise][failures]") {
  Eigen::VectorXd x = Eigen::Vector3d(4, -2, 1);
  const LbfgsEngine engine = each_engine();
  const Summary s = minimise_lbfgs(misleading, x, quiet(500, engine));
  INFO(to_string(engine) << ": " << s.brief_report());
  CHECK(line_search_gave_up(s));
  if (engine == LbfgsEngine::Nlopt) CHECK(s.message == nlopt_result_message(s.nlopt_result));
  else CHECK(s.nlopt_result == 0);  // NLopt did not run
  CHECK(s.restarts >= 1);             // the first run improved on its start: a fresh one went on
  CHECK(s.segments == s.restarts + 1);
  CHECK(s.iterations < 500);          // and one that found nothing better stopped training
  CHECK_FALSE(s.converged);
  CHECK(s.final_objective < s.initial_objective);
  CHECK(f_of(x) == s.final_objective);  // x is the best point
}

TEST_CASE("without restarts a line search that gives up stops the run at once", "[optimise][failures]") {
  Eigen::VectorXd x = Eigen::Vector3d(4, -2, 1);
  LbfgsOptions o = quiet(500, each_engine());
  o.restart_on_failure = false;
  const Summary s = minimise_lbfgs(misleading, x, o);
  INFO(s.brief_report());
  CHECK(line_search_gave_up(s));
  CHECK(s.restarts == 0);
  CHECK(s.segments == 1);
  CHECK(f_of(x) == s.final_objective);
}

TEST_CASE("a line search that gives up at the start changes nothing", "[optimise][failures]") {
  const Eigen::VectorXd x0 = Eigen::Vector2d(0.5, 0.05);  // f < 1: the gradient misleads from the start
  Eigen::VectorXd x = x0;
  const Summary s = minimise_lbfgs(misleading, x, quiet(100, each_engine()));
  INFO(s.brief_report());
  CHECK(line_search_gave_up(s));
  CHECK(s.restarts == 0);  // nothing better than the start was found: no restart
  CHECK(s.segments == 1);
  CHECK(x == x0);
  CHECK(s.final_objective == f_of(x0));
}

TEST_CASE("an error at the first point of a run stops it, naming the error", "[optimise][failures]") {
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(2, 1.0);
  Eigen::VectorXd x = x0;
  auto f = [](const Eigen::VectorXd&, Eigen::VectorXd&) -> double { throw Error("no Cholesky at the start"); };
  const Summary s = minimise_lbfgs(f, x, quiet(50, each_engine()));
  CHECK(s.termination == "ERROR");
  CHECK_THAT(s.message, Contains("stopped by an error in the objective: no Cholesky at the start"));
  CHECK(s.iterations == 1);
  CHECK(x == x0);
}

TEST_CASE("an exception other than tclvm::Error from the objective stops the run at once", "[optimise][failures]") {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(2, 3.0);
  int calls = 0;
  auto f = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    if (++calls == 2) throw std::runtime_error("a bug in the objective");
    g = 2 * xx;
    return xx.squaredNorm();
  };
  const Summary s = minimise_lbfgs(f, x, quiet(50, each_engine()));
  CHECK(s.termination == "ERROR");
  CHECK_THAT(s.message, Contains("a bug in the objective"));
  CHECK(calls == 2);  // not called again after it
  CHECK(s.rejected_steps == 0);  // not a trial point to back off from
  CHECK(x == Eigen::VectorXd::Constant(2, 3.0));  // the only point evaluated
  CHECK(s.final_objective == 18);
}

TEST_CASE("a gradient of the wrong size is an error naming both sizes", "[optimise][failures]") {
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 1.0);
  auto f = [](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    g = Eigen::VectorXd::Zero(2);
    return xx.squaredNorm();
  };
  const Summary s = minimise_lbfgs(f, x, quiet(10, each_engine()));
  CHECK(s.termination == "ERROR");
  CHECK_THAT(s.message, Contains("gradient of size 2 for 3 parameters"));
}

TEST_CASE("arguments NLopt cannot take are refused before it runs", "[optimise][failures]") {
  auto f = [](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    g = 2 * xx;
    return xx.squaredNorm();
  };
  Eigen::VectorXd empty, x = Eigen::VectorXd::Ones(2);
  CHECK_THROWS_WITH(minimise_lbfgs(f, empty, quiet(10)), Contains("empty parameter vector"));
  CHECK_THROWS_WITH(minimise_lbfgs(f, x, quiet(10), {}, -1), Contains("start_iteration < 0"));
  CHECK_THROWS_WITH(minimise_lbfgs(f, x, quiet(std::numeric_limits<long>::max())), Contains("exceeds NLopt's limit"));
  LbfgsOptions bad = quiet(10);
  bad.memory = 0;
  CHECK_THROWS_WITH(minimise_lbfgs(f, x, bad), Contains("memory"));
}

// NLopt's L-BFGS overflows an int counter past kMaxLbfgsParameters (lbfgs.h) and stops after
// one evaluation with FAILURE, as a GP-LVM with 10^6 rows did (3 x 10^6 latent values):
// refused with the reason, while the largest size it handles trains.
TEST_CASE("more parameters than NLopt's L-BFGS handles are refused naming the limit, and the limit itself trains",
          "[optimise][failures]") {
  const auto quadratic = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const Eigen::ArrayXd c = 1.0 + Eigen::ArrayXd::LinSpaced(x.size(), 0, 1);
    g = (2 * c * x.array()).matrix();
    return (c * x.array().square()).sum();
  };
  LbfgsOptions o = quiet(4, LbfgsEngine::Nlopt);  // auto would take the own engine above the limit
  o.memory = 1;  // NLopt's work arrays then hold 8 vectors of the 2.1 million
  Eigen::VectorXd too_many = Eigen::VectorXd::Ones(kMaxLbfgsParameters + 1);
  CHECK_THROWS_WITH(minimise_lbfgs(quadratic, too_many, o),
                    Contains(std::to_string(kMaxLbfgsParameters + 1) + " parameters exceed the " +
                             std::to_string(kMaxLbfgsParameters)) && Contains("overflows"));
  Eigen::VectorXd at_limit = Eigen::VectorXd::Ones(kMaxLbfgsParameters);
  const double f0 = (1.0 + Eigen::ArrayXd::LinSpaced(at_limit.size(), 0, 1)).sum();
  const Summary s = minimise_lbfgs(quadratic, at_limit, o);
  CHECK(s.termination == "MAXEVAL_REACHED");
  CHECK(s.engine == LbfgsEngine::Nlopt);
  CHECK(s.iterations == 4);
  CHECK(s.final_objective < 0.5 * f0);
}
