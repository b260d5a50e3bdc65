// The L-BFGS wrapper: convergence, option validation, result messages, errors from the
// objective, exact resumption across segments and the SIGINT checkpoint. The contract is
// the same for both engines: each case that runs one runs on both (GENERATE).
#include <catch2/catch.hpp>
#include <csignal>
#include <limits>

#include "optimise/lbfgs.h"
#include "support/test_functions.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::optimise;

namespace {
using test::rosenbrock;
Eigen::VectorXd start(int n) { return test::rosenbrock_start(n); }
LbfgsEngine each_engine() { return GENERATE(LbfgsEngine::Nlopt, LbfgsEngine::Eigen); }
}  // namespace

TEST_CASE("L-BFGS minimises the Rosenbrock function", "[optimise]") {
  Eigen::VectorXd x = start(6);
  LbfgsOptions o;
  o.engine = each_engine();
  INFO("engine " << to_string(o.engine));
  o.max_iterations = 2000;
  o.ftol_rel = 1e-14;
  o.stop_on_signal = false;
  long calls = 0;
  Callbacks cb;
  cb.progress = [&](const Progress& p) {
    ++calls;
    CHECK(p.iteration == calls);
    CHECK(p.best_objective <= p.objective);
    CHECK(p.gradient_norm >= 0);
    CHECK(p.eta_seconds >= 0);
  };
  const Summary s = minimise_lbfgs(rosenbrock, x, o, cb);
  INFO(s.brief_report());
  // NLopt stops on a gradient test of its own (SUCCESS near |g| 1e-9); the own engine has
  // none and runs on to round-off at this minimum of value 0, where no step lowers the
  // objective and its line search ends the run (LINE_SEARCH_FAILED).
  if (o.engine == LbfgsEngine::Nlopt) CHECK(s.converged);
  else CHECK((s.converged || s.termination == "LINE_SEARCH_FAILED"));
  CHECK(s.engine == o.engine);
  CHECK(s.iterations == calls);
  CHECK(s.final_objective < 1e-10);
  CHECK((x.array() - 1).abs().maxCoeff() < 1e-4);
  CHECK(s.final_objective < s.initial_objective);
  CHECK_FALSE(s.brief_report().empty());
}

TEST_CASE("LbfgsOptions name the field and the accepted values", "[optimise]") {
  LbfgsOptions o;
  o.max_iterations = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("max_iterations") && Catch::Contains(">= 1"));
  o = {};
  o.ftol_rel = -1;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("ftol_rel"));
  o = {};
  o.xtol_rel = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("xtol_rel"));
  o = {};
  o.memory = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("memory"));
  o = {};
  o.checkpoint_every = 10;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("segment_length"));
  o.segment_length = 4;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("multiple of segment_length"));
  o.segment_length = 5;
  CHECK_NOTHROW(o.validate());
}

TEST_CASE("every NLopt result code has a name and a message", "[optimise]") {
  for (int code = -5; code <= 6; ++code) {
    if (code == 0) continue;
    CHECK(nlopt_result_name(code).find("UNKNOWN") == std::string::npos);
    CHECK(nlopt_result_message(code).find("unknown") == std::string::npos);
  }
  CHECK(nlopt_result_name(42).find("UNKNOWN") != std::string::npos);
}

TEST_CASE("a persistently non-finite objective stops the run with a NumericalError summary", "[optimise]") {
  Eigen::VectorXd x = start(4);
  LbfgsOptions o;
  o.engine = each_engine();
  o.max_iterations = 100;
  o.stop_on_signal = false;
  int n = 0;
  auto f = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    double v = rosenbrock(xx, g);
    if (++n >= 5) return std::numeric_limits<double>::quiet_NaN();
    return v;
  };
  const Summary s = minimise_lbfgs(f, x, o);
  // Rejected points are answered with +inf for the line search; it gives up (NLopt's
  // FAILURE, the own engine's LINE_SEARCH_FAILED) or 21 in a row stop the run
  // (NUMERICAL_ERROR). Either way the summary names the cause.
  INFO(s.brief_report());
  CHECK((s.termination == "NUMERICAL_ERROR" || s.termination == "FAILURE" || s.termination == "LINE_SEARCH_FAILED"));
  CHECK_THAT(s.message, Catch::Contains("objective is nan at iteration"));
  CHECK(s.rejected_steps >= 1);
  CHECK_FALSE(s.converged);
  CHECK(std::isfinite(s.final_objective));
  CHECK(x.allFinite());
}

TEST_CASE("segmented runs resume exactly from a boundary checkpoint", "[optimise]") {
  LbfgsOptions o;
  o.engine = each_engine();
  o.max_iterations = 60;
  o.segment_length = 10;
  o.checkpoint_every = 20;
  o.stop_on_signal = false;
  // Uninterrupted run, recording the checkpoint at iteration 20 and the iterates after it.
  Eigen::VectorXd x = start(6), saved;
  long saved_iter = -1;
  std::vector<double> uninterrupted;
  auto f_record = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    double v = rosenbrock(xx, g);
    uninterrupted.push_back(v);
    return v;
  };
  Callbacks cb;
  cb.checkpoint = [&](const Eigen::VectorXd& xc, long it, double, CheckpointReason r) {
    CHECK(r == CheckpointReason::Periodic);
    if (it == 20) {
      saved = xc;
      saved_iter = it;
    }
  };
  const Summary full = minimise_lbfgs(f_record, x, o, cb);
  REQUIRE(saved_iter == 20);
  REQUIRE(full.iterations == 60);
  // Resumed run from the checkpoint.
  std::vector<double> resumed;
  auto f_resumed = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    double v = rosenbrock(xx, g);
    resumed.push_back(v);
    return v;
  };
  Eigen::VectorXd x2 = saved;
  const Summary rest = minimise_lbfgs(f_resumed, x2, o, {}, saved_iter);
  CHECK(rest.iterations == 60);
  REQUIRE(resumed.size() == 40);
  for (size_t i = 0; i < resumed.size(); ++i) CHECK(resumed[i] == uninterrupted[20 + i]);
  CHECK((x2 - x).norm() == 0.0);
}

TEST_CASE("SIGINT during training writes a checkpoint and stops", "[optimise]") {
  Eigen::VectorXd x = start(6);
  LbfgsOptions o;
  o.engine = each_engine();
  o.max_iterations = 500;
  int checkpoints = 0;
  long at = -1;
  Callbacks cb;
  cb.progress = [&](const Progress& p) {
    if (p.iteration == 7) std::raise(SIGINT);
  };
  cb.checkpoint = [&](const Eigen::VectorXd& xc, long it, double f, CheckpointReason r) {
    CHECK(r == CheckpointReason::Signal);
    ++checkpoints;
    at = it;
    CHECK(xc.allFinite());
  };
  const Summary s = minimise_lbfgs(rosenbrock, x, o, cb);
  CHECK(s.interrupted);
  CHECK(s.signal == SIGINT);
  CHECK(s.termination == "SIGNAL");
  CHECK(checkpoints == 1);
  CHECK(at == 7);
  CHECK(s.iterations == 7);
}

TEST_CASE("a trial point the objective cannot evaluate is rejected and the run goes on", "[optimise]") {
  Eigen::VectorXd x = start(4);
  LbfgsOptions o;
  o.engine = each_engine();
  o.max_iterations = 3000;
  o.ftol_rel = 1e-14;
  o.stop_on_signal = false;
  // Points far from the start throw, as a hyperparameter overflow would.
  auto f = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    if (xx.cwiseAbs().maxCoeff() > 3) throw NumericalError("parameter out of range");
    return rosenbrock(xx, g);
  };
  long rejected = 0;
  auto counted = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    try {
      return f(xx, g);
    } catch (const NumericalError&) {
      ++rejected;
      throw;
    }
  };
  const Summary s = minimise_lbfgs(counted, x, o);
  INFO(s.brief_report());
  CHECK(s.converged);
  CHECK(s.rejected_steps == rejected);  // every throw was a trial point backed off from
  CHECK((x.array() - 1).abs().maxCoeff() < 1e-3);
}

TEST_CASE("a SIGINT in a segmented run rolls back to the segment's start, and resuming from there is the "
          "uninterrupted run",
          "[optimise]") {
  LbfgsOptions o;
  o.engine = each_engine();
  INFO("engine " << to_string(o.engine));
  o.max_iterations = 50;
  o.segment_length = 10;
  // NLopt may pass its evaluation budget inside a line search, so segments need not end on
  // multiples of 10: the test reads where they fell rather than assuming it.
  std::vector<double> uninterrupted;
  auto f_record = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    const double v = rosenbrock(xx, g);
    uninterrupted.push_back(v);
    return v;
  };
  Eigen::VectorXd x_full = start(6);
  const Summary full = minimise_lbfgs(f_record, x_full, o);
  REQUIRE(full.iterations >= 50);
  REQUIRE(uninterrupted.size() == static_cast<size_t>(full.iterations));
  // The same run, interrupted at evaluation 27: it keeps the state where its segment began.
  Callbacks cb;
  cb.progress = [&](const Progress& p) {
    if (p.iteration == 27) std::raise(SIGINT);
  };
  long saved_at = -1;
  Eigen::VectorXd saved;
  cb.checkpoint = [&](const Eigen::VectorXd& xc, long it, double, CheckpointReason r) {
    CHECK(r == CheckpointReason::Signal);
    saved = xc;
    saved_at = it;
  };
  Eigen::VectorXd x = start(6);
  const Summary s = minimise_lbfgs(rosenbrock, x, o, cb);
  CHECK(s.interrupted);
  CHECK(s.interrupted_at == 27);
  CHECK(s.iterations == saved_at);
  REQUIRE(saved_at >= 10);  // a segment boundary past the first segment
  REQUIRE(saved_at < 27);
  CHECK(x == saved);
  std::vector<double> resumed;
  auto f_resumed = [&](const Eigen::VectorXd& xx, Eigen::VectorXd& g) {
    const double v = rosenbrock(xx, g);
    resumed.push_back(v);
    return v;
  };
  const Summary rest = minimise_lbfgs(f_resumed, x, o, {}, saved_at);
  CHECK(rest.iterations == full.iterations);
  REQUIRE(resumed.size() == uninterrupted.size() - static_cast<size_t>(saved_at));
  for (size_t i = 0; i < resumed.size(); ++i) CHECK(resumed[i] == uninterrupted[saved_at + i]);
  CHECK((x - x_full).norm() == 0.0);
}
