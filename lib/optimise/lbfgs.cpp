#include "optimise/lbfgs.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <nlopt.hpp>
#include <optional>
#include <sstream>

#include "optimise/signal_guard.h"
#include "util/error.h"

namespace tclvm::optimise {

void LbfgsOptions::validate() const {
  auto bad = [](const std::string& field, const std::string& value, const std::string& accepted) {
    throw Error("LbfgsOptions." + field + " = " + value + ": must be " + accepted);
  };
  if (max_iterations < 1) bad("max_iterations", std::to_string(max_iterations), ">= 1");
  for (auto [name, v] : {std::pair{"ftol_rel", ftol_rel}, {"ftol_abs", ftol_abs}, {"xtol_rel", xtol_rel}})
    if (!(v >= 0) || !std::isfinite(v)) bad(name, std::to_string(v), "finite and >= 0 (0 switches it off)");
  if (memory < 1 || memory > 1000) bad("memory", std::to_string(memory), "in [1, 1000]");
  if (!(objective_scale > 0) || !std::isfinite(objective_scale))
    bad("objective_scale", std::to_string(objective_scale), "finite and > 0");
  if (max_rejected_steps < 0) bad("max_rejected_steps", std::to_string(max_rejected_steps), ">= 0");
  if (segment_length < 0) bad("segment_length", std::to_string(segment_length), ">= 0 (0: no restarts)");
  if (checkpoint_every < 0) bad("checkpoint_every", std::to_string(checkpoint_every), ">= 0 (0: never)");
  if (checkpoint_every > 0 && segment_length > 0 && checkpoint_every % segment_length != 0)
    bad("checkpoint_every", std::to_string(checkpoint_every),
        "a multiple of segment_length (" + std::to_string(segment_length) +
            ") so that every checkpoint falls on a segment boundary");
  if (checkpoint_every > 0 && segment_length == 0)
    bad("segment_length", "0", "> 0 when checkpoint_every > 0 (checkpoints sit on segment boundaries)");
}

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

std::string Summary::brief_report() const {
  std::ostringstream s;
  s.precision(10);
  s << termination << ": " << message << "; " << iterations << " iterations in " << segments
    << " segment(s)";
  if (restarts > 0) s << " (" << restarts << " restart(s) after a line-search failure)";
  if (rejected_steps > 0) s << ", " << rejected_steps << " rejected trial point(s)";
  s << ", " << seconds << " s; objective " << initial_objective << " -> "
    << final_objective;
  return s.str();
}

namespace {

struct RunState {
  const Function* f;
  const LbfgsOptions* options;
  const Callbacks* callbacks;
  nlopt::opt* opt = nullptr;
  Eigen::VectorXd x, grad;
  Eigen::VectorXd best_x;
  double best_f = HUGE_VAL;
  long iteration = 0;            // total evaluations
  long run_evaluations = 0;      // evaluations in this call (for the rate)
  std::chrono::steady_clock::time_point start;
  std::exception_ptr error;
  int signal = 0;
  long rejected = 0;             // consecutive rejected trial points
  long total_rejected = 0;
  long segment_evaluations = 0;  // in the current NLopt run
  std::string last_rejection;
  bool first = true;
  double initial_f = 0;
  double segment_start_f = HUGE_VAL;  // value at the point the current NLopt run started from
};

double evaluate(unsigned n, const double* xp, double* gp, void* data) {
  auto& s = *static_cast<RunState*>(data);
  // NLopt's L-BFGS looks at force_stop only between its own steps and may call again:
  // once stopped, answer without evaluating or counting.
  if (s.error || s.signal) {
    if (gp) std::fill(gp, gp + n, 0.0);
    return HUGE_VAL;
  }
  Eigen::Map<const Eigen::VectorXd> xin(xp, n);
  s.x = xin;
  double value;
  try {
    value = (*s.f)(s.x, s.grad);
    if (s.grad.size() != static_cast<Eigen::Index>(n))
      throw Error("objective returned a gradient of size " + std::to_string(s.grad.size()) +
                  " for " + std::to_string(n) + " parameters");
    if (!std::isfinite(value))
      throw NumericalError("objective is " + std::to_string(value) + " at iteration " +
                           std::to_string(s.iteration + 1));
    if (!s.grad.allFinite()) {
      Eigen::Index bad = 0;
      for (Eigen::Index i = 0; i < s.grad.size(); ++i)
        if (!std::isfinite(s.grad[i])) { bad = i; break; }
      throw NumericalError("gradient entry " + std::to_string(bad) + " is " +
                           std::to_string(s.grad[bad]) + " at iteration " +
                           std::to_string(s.iteration + 1));
    }
  } catch (const Error& e) {
    // A trial point the model cannot evaluate (a hyperparameter overflowing, a matrix that
    // is not positive definite even with jitter): reject it with +inf so the line search
    // backtracks, unless it is where the segment starts or it keeps happening.
    if (gp) std::fill(gp, gp + n, 0.0);
    ++s.iteration;
    ++s.run_evaluations;
    if (s.segment_evaluations == 0 || ++s.rejected > s.options->max_rejected_steps) {
      s.error = std::current_exception();
      s.opt->force_stop();
    } else {
      s.last_rejection = e.what();
      ++s.total_rejected;
      ++s.segment_evaluations;
    }
    return HUGE_VAL;
  } catch (...) {
    s.error = std::current_exception();
    s.opt->force_stop();
    if (gp) std::fill(gp, gp + n, 0.0);
    return HUGE_VAL;
  }
  s.rejected = 0;
  if (s.segment_evaluations == 0) s.segment_start_f = value;  // NLopt evaluates its start first
  ++s.segment_evaluations;
  if (gp)
    for (unsigned i = 0; i < n; ++i) gp[i] = s.options->objective_scale * s.grad[i];
  ++s.iteration;
  ++s.run_evaluations;
  if (s.first) {
    s.initial_f = value;
    s.first = false;
  }
  if (value < s.best_f) {
    s.best_f = value;
    s.best_x = s.x;
  }
  if (s.callbacks->progress) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - s.start).count();
    Progress p;
    p.iteration = s.iteration;
    p.objective = value;
    p.best_objective = s.best_f;
    p.gradient_norm = s.grad.norm();
    p.seconds_per_iteration = elapsed / s.run_evaluations;
    p.eta_seconds = p.seconds_per_iteration * (s.options->max_iterations - s.iteration);
    s.callbacks->progress(p);
  }
  if (s.options->stop_on_signal && SignalGuard::received()) {
    s.signal = SignalGuard::received();
    s.opt->force_stop();
  }
  return s.options->objective_scale * value;
}

}  // namespace

Summary minimise_lbfgs(const Function& f, Eigen::VectorXd& x, const LbfgsOptions& options,
                       const Callbacks& callbacks, long start_iteration) {
  options.validate();
  if (x.size() == 0) throw Error("minimise_lbfgs: empty parameter vector");
  if (x.size() > kMaxLbfgsParameters)
    throw Error("minimise_lbfgs: " + std::to_string(x.size()) + " parameters exceed the " +
                std::to_string(kMaxLbfgsParameters) +
                " that NLopt's L-BFGS (Luksan's PLIS) can take: its restart counter, 999 times the parameter count, "
                "is an int and overflows, and the run then stops with FAILURE after its first evaluation (a GP-LVM "
                "with q = 3 passes it at about N = 716,500 rows; splitting the rows over MPI ranks does not help: rank 0's "
                "optimiser holds every latent point)");
  if (options.max_iterations > std::numeric_limits<int>::max())
    throw Error("minimise_lbfgs: max_iterations " + std::to_string(options.max_iterations) +
                " exceeds NLopt's limit of " + std::to_string(std::numeric_limits<int>::max()) + " evaluations");
  if (start_iteration < 0) throw Error("minimise_lbfgs: start_iteration < 0");
  std::optional<SignalGuard> guard;
  if (options.stop_on_signal) guard.emplace();

  RunState s;
  s.f = &f;
  s.options = &options;
  s.callbacks = &callbacks;
  s.iteration = start_iteration;
  s.best_x = x;
  s.start = std::chrono::steady_clock::now();

  Summary summary;
  summary.iterations = start_iteration;
  int result = 0;
  bool stop = false;
  // Where the current NLopt run began: with segments, a signal keeps this state rather
  // than the best point so far, because only it resumes exactly (NLopt's L-BFGS memory
  // cannot be saved, and a fresh one from a mid-segment point takes other steps).
  Eigen::VectorXd run_start_x = x;
  long run_start_iteration = start_iteration;
  while (!stop && s.iteration < options.max_iterations) {
    long budget = options.max_iterations - s.iteration;
    if (options.segment_length > 0)
      budget = std::min(budget, options.segment_length - s.iteration % options.segment_length);
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
    s.opt = &opt;
    opt.set_min_objective(&evaluate, &s);
    opt.set_maxeval(static_cast<int>(budget));
    opt.set_vector_storage(static_cast<unsigned>(options.memory));
    if (options.ftol_rel > 0) opt.set_ftol_rel(options.ftol_rel);
    if (options.ftol_abs > 0) opt.set_ftol_abs(options.ftol_abs);
    if (options.xtol_rel > 0) opt.set_xtol_rel(options.xtol_rel);
    // Each segment starts at the best point so far, whatever NLopt returned.
    std::vector<double> xv(s.best_x.data(), s.best_x.data() + s.best_x.size());
    double fmin = 0;
    // The best point of THIS segment decides where the next one starts; reset the record
    // so that segment boundaries depend only on the point they start from.
    const double carried_f = s.best_f;
    s.best_f = HUGE_VAL;
    const long before = s.iteration;
    s.segment_evaluations = 0;
    s.segment_start_f = carried_f;
    run_start_x = s.best_x;
    run_start_iteration = before;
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
    s.opt = nullptr;
    ++summary.segments;
    if (s.best_f == HUGE_VAL) s.best_f = carried_f;  // nothing evaluated successfully
    if (s.error) break;
    if (s.signal) break;
    // NLopt's line search gives up now and then far from a minimum (FAILURE, or
    // ROUNDOFF_LIMITED); a fresh L-BFGS run from the best point usually goes on. Only a
    // run that found nothing better stops training. (Deterministic, so resumption stays exact.)
    // "Better" than the value at the run's own start point: the first run carries no
    // earlier value (carried_f is +inf), and a first run stuck at its start is not progress.
    const bool line_search_gave_up = result == NLOPT_FAILURE || result == NLOPT_ROUNDOFF_LIMITED;
    if (line_search_gave_up && options.restart_on_failure && s.best_f < std::min(carried_f, s.segment_start_f)) {
      ++summary.restarts;
    } else if (result != NLOPT_MAXEVAL_REACHED) {
      stop = true;
    }
    if (s.iteration == before) stop = true;  // no progress possible
    if (options.checkpoint_every > 0 && callbacks.checkpoint &&
        s.iteration % options.checkpoint_every == 0 && s.iteration < options.max_iterations && !stop)
      callbacks.checkpoint(s.best_x, s.iteration, s.best_f, CheckpointReason::Periodic);
  }
  x = s.best_x;
  summary.nlopt_result = result;
  summary.iterations = s.iteration;
  summary.rejected_steps = s.total_rejected;
  summary.initial_objective = s.initial_f;
  summary.final_objective = s.best_f;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.start).count();
  if (s.error) {
    summary.kind = Termination::ObjectiveError;
    summary.termination = "ERROR";
    try {
      std::rethrow_exception(s.error);
    } catch (const NumericalError& e) {
      summary.kind = Termination::NumericalError;
      summary.termination = "NUMERICAL_ERROR";
      summary.message = e.what();
    } catch (const std::exception& e) {
      summary.message = e.what();
    }
    summary.message = "stopped by an error in the objective: " + summary.message;
  } else if (s.signal) {
    summary.interrupted = true;
    summary.signal = s.signal;
    summary.interrupted_at = s.iteration;
    summary.kind = Termination::Signal;
    summary.termination = "SIGNAL";
    summary.message = std::string("stopped by ") + (s.signal == SIGINT ? "SIGINT" : s.signal == SIGTERM ? "SIGTERM" : "signal " + std::to_string(s.signal)) +
                      " at iteration " + std::to_string(s.iteration);
    if (options.segment_length > 0 && run_start_iteration < s.iteration) {
      // Back to where this NLopt run began, so that resuming repeats its iterations exactly.
      x = run_start_x;
      summary.iterations = run_start_iteration;
      summary.final_objective = s.segment_start_f;
      summary.message += "; kept the state at iteration " + std::to_string(run_start_iteration) +
                         ", where the current segment began, so that --resume repeats an uninterrupted run exactly";
    } else if (options.segment_length == 0) {
      summary.message += "; kept the best point so far (without segments a resumed run starts a fresh L-BFGS "
                         "memory there, so it is not bit for bit the uninterrupted run)";
    }
    if (options.checkpoint_on_signal && callbacks.checkpoint)
      callbacks.checkpoint(x, summary.iterations, summary.final_objective, CheckpointReason::Signal);
  } else {
    summary.kind = termination_of(result);
    summary.termination = nlopt_result_name(result);
    summary.message = nlopt_result_message(result);
    if (s.rejected > 0)
      summary.message += "; the last " + std::to_string(s.rejected) +
                         " trial point(s) could not be evaluated: " + s.last_rejection;
    else if (s.total_rejected > 0)
      summary.message += "; last rejected trial point: " + s.last_rejection;
    summary.converged = summary.kind == Termination::Converged;
  }
  return summary;
}

}  // namespace tclvm::optimise
