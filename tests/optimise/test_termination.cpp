// The typed termination: every NLopt result code maps to the outcome code acts on, and
// the summary of a run that met an error in the objective says so by type.
#include <catch2/catch.hpp>

#include <nlopt.h>
#include <stdexcept>

#include "optimise/lbfgs.h"
#include "util/error.h"

using namespace tclvm;
using optimise::Termination;

TEST_CASE("termination: NLopt's result codes map to outcomes", "[optimise][termination]") {
  CHECK(optimise::termination_of(NLOPT_FTOL_REACHED) == Termination::Converged);
  CHECK(optimise::termination_of(NLOPT_XTOL_REACHED) == Termination::Converged);
  CHECK(optimise::termination_of(NLOPT_SUCCESS) == Termination::Converged);
  CHECK(optimise::termination_of(NLOPT_STOPVAL_REACHED) == Termination::Converged);
  CHECK(optimise::termination_of(NLOPT_MAXEVAL_REACHED) == Termination::IterationLimit);
  CHECK(optimise::termination_of(NLOPT_MAXTIME_REACHED) == Termination::IterationLimit);
  CHECK(optimise::termination_of(NLOPT_ROUNDOFF_LIMITED) == Termination::Stalled);
  CHECK(optimise::termination_of(NLOPT_FAILURE) == Termination::Stalled);
  CHECK(optimise::termination_of(NLOPT_FORCED_STOP) == Termination::Stalled);
  CHECK(optimise::termination_of(NLOPT_INVALID_ARGS) == Termination::OptimiserError);
  CHECK(optimise::termination_of(NLOPT_OUT_OF_MEMORY) == Termination::OptimiserError);
}

TEST_CASE("termination: an objective that throws ends the run as a typed failure", "[optimise][termination]") {
  optimise::LbfgsOptions o;
  o.max_iterations = 20;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(2, 1.0);
  // An error at the first point of a run stops it (later ones are first retried as
  // rejected trial points).
  const auto failing = [](auto error) {
    return [error](const Eigen::VectorXd&, Eigen::VectorXd&) -> double { throw error; };
  };
  const optimise::Summary s = optimise::minimise_lbfgs(failing(NumericalError("Cholesky failed")), x, o);
  CHECK(s.kind == Termination::NumericalError);
  CHECK(s.termination == "NUMERICAL_ERROR");
  CHECK(s.objective_failed());
  const optimise::Summary other = optimise::minimise_lbfgs(failing(std::runtime_error("disk full")), x, o);
  CHECK(other.kind == Termination::ObjectiveError);
  CHECK(other.termination == "ERROR");
  CHECK(other.objective_failed());
  Eigen::VectorXd y = Eigen::VectorXd::Constant(2, 1.0);
  const optimise::Summary ok = optimise::minimise_lbfgs(
      [](const Eigen::VectorXd& v, Eigen::VectorXd& g) {
        g = 2 * v;
        return v.squaredNorm();
      },
      y, o);
  CHECK_FALSE(ok.objective_failed());
  CHECK(ok.kind == optimise::termination_of(ok.nlopt_result));
  CHECK(ok.converged == (ok.kind == Termination::Converged));
}
