#include "optimise/lbfgs_nlopt.h"

#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

namespace tclvm::optimise {

std::string nlopt_result_name(int code) {
  switch (code) {
    case NLOPT_FAILURE: return "FAILURE";
    case NLOPT_INVALID_ARGS: return "INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED: return "ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP: return "FORCED_STOP";
    case NLOPT_SUCCESS: return "SUCCESS";
    case NLOPT_STOPVAL_REACHED: return "STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED: return "FTOL_REACHED";
    case NLOPT_XTOL_REACHED: return "XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED: return "MAXTIME_REACHED";
  }
  return "UNKNOWN(" + std::to_string(code) + ")";
}

Termination termination_of(int code) {
  switch (code) {
    case NLOPT_SUCCESS:
    case NLOPT_STOPVAL_REACHED:
    case NLOPT_FTOL_REACHED:
    case NLOPT_XTOL_REACHED: return Termination::Converged;
    case NLOPT_MAXEVAL_REACHED:
    case NLOPT_MAXTIME_REACHED: return Termination::IterationLimit;
    case NLOPT_INVALID_ARGS:
    case NLOPT_OUT_OF_MEMORY: return Termination::OptimiserError;
  }
  return Termination::Stalled;  // FAILURE, ROUNDOFF_LIMITED, FORCED_STOP
}

std::string nlopt_result_message(int code) {
  switch (code) {
    case NLOPT_FAILURE:
      return "NLopt failed (generic failure; often a line search that found no decrease)";
    case NLOPT_INVALID_ARGS: return "NLopt rejected its arguments (dimension, bounds or options)";
    case NLOPT_OUT_OF_MEMORY: return "NLopt ran out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "stopped: rounding errors limit further progress (the point is usable)";
    case NLOPT_FORCED_STOP: return "stopped on request (signal or error in the objective)";
    case NLOPT_SUCCESS: return "converged (generic success)";
    case NLOPT_STOPVAL_REACHED: return "converged: the objective reached the stop value";
    case NLOPT_FTOL_REACHED: return "converged: objective change below ftol";
    case NLOPT_XTOL_REACHED: return "converged: parameter change below xtol";
    case NLOPT_MAXEVAL_REACHED: return "iteration limit reached";
    case NLOPT_MAXTIME_REACHED: return "time limit reached";
  }
  return "unknown NLopt result code " + std::to_string(code);
}

namespace detail {
namespace {

struct Call {
  Evaluator* evaluate;
  nlopt::opt* opt;
  Eigen::VectorXd x, g;
};

double nlopt_objective(unsigned n, const double* xp, double* gp, void* data) {
  auto& c = *static_cast<Call*>(data);
  c.x = Eigen::Map<const Eigen::VectorXd>(xp, n);
  const double value = (*c.evaluate)(c.x, c.g);
  if (gp) Eigen::Map<Eigen::VectorXd>(gp, n) = c.g;
  if (c.evaluate->stopped()) c.opt->force_stop();
  return value;
}

}  // namespace

SegmentRunner nlopt_segments(const LbfgsOptions& options) {
  return [&options](Evaluator& evaluate, const Eigen::VectorXd& x0, long budget) {
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x0.size()));
    Call call{&evaluate, &opt, {}, {}};
    opt.set_min_objective(&nlopt_objective, &call);
    opt.set_maxeval(static_cast<int>(budget));
    opt.set_vector_storage(static_cast<unsigned>(options.memory));
    if (options.ftol_rel > 0) opt.set_ftol_rel(options.ftol_rel);
    if (options.ftol_abs > 0) opt.set_ftol_abs(options.ftol_abs);
    if (options.xtol_rel > 0) opt.set_xtol_rel(options.xtol_rel);
    std::vector<double> xv(x0.data(), x0.data() + x0.size());
    double fmin = 0;
    int result = 0;
    try {
      result = opt.optimize(xv, fmin);
    } catch (const nlopt::forced_stop&) {
      result = NLOPT_FORCED_STOP;
    } catch (const nlopt::roundoff_limited&) {
      result = NLOPT_ROUNDOFF_LIMITED;
    } catch (const std::bad_alloc&) {
      result = NLOPT_OUT_OF_MEMORY;
    } catch (const std::invalid_argument&) {
      result = NLOPT_INVALID_ARGS;
    } catch (const std::runtime_error&) {
      result = NLOPT_FAILURE;
    }
    return segment_end_of(result);
  };
}

SegmentEnd segment_end_of(int code) {
  SegmentEnd end;
  end.nlopt_code = code;
  end.budget_spent = code == NLOPT_MAXEVAL_REACHED;
  end.line_search_gave_up = code == NLOPT_FAILURE || code == NLOPT_ROUNDOFF_LIMITED;
  end.kind = termination_of(code);
  end.name = nlopt_result_name(code);
  end.message = nlopt_result_message(code);
  return end;
}

}  // namespace detail
}  // namespace tclvm::optimise
