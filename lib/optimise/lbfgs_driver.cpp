#include "optimise/lbfgs_driver.h"

#include <cmath>
#include <csignal>
#include <optional>

#include "optimise/signal_guard.h"
#include "util/error.h"

namespace tclvm::optimise::detail {

bool within_tolerance(double old_value, double new_value, double rel_tol, double abs_tol) {
  if (std::isinf(old_value)) return false;
  const double change = std::fabs(new_value - old_value);
  return change < abs_tol || change < rel_tol * 0.5 * (std::fabs(new_value) + std::fabs(old_value)) ||
         (rel_tol > 0 && new_value == old_value);
}

Evaluator::Evaluator(const Function& f, const LbfgsOptions& options, const Callbacks& callbacks,
                     long start_iteration)
    : f_(&f), options_(&options), callbacks_(&callbacks), iteration_(start_iteration),
      start_(std::chrono::steady_clock::now()) {}

double Evaluator::operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  const Eigen::Index n = x.size();
  // NLopt's L-BFGS looks at force_stop only between its own steps and may call again:
  // once stopped, answer without evaluating or counting.
  if (stopped()) {
    g.setZero(n);
    return HUGE_VAL;
  }
  x_ = x;
  double value;
  try {
    value = (*f_)(x_, grad_);
    if (grad_.size() != n)
      throw Error("objective returned a gradient of size " + std::to_string(grad_.size()) + " for " +
                  std::to_string(n) + " parameters");
    if (!std::isfinite(value))
      throw NumericalError("objective is " + std::to_string(value) + " at iteration " +
                           std::to_string(iteration_ + 1));
    if (!grad_.allFinite()) {
      Eigen::Index bad = 0;
      for (Eigen::Index i = 0; i < grad_.size(); ++i)
        if (!std::isfinite(grad_[i])) {
          bad = i;
          break;
        }
      throw NumericalError("gradient entry " + std::to_string(bad) + " is " + std::to_string(grad_[bad]) +
                           " at iteration " + std::to_string(iteration_ + 1));
    }
  } catch (const Error& e) {
    // A trial point the model cannot evaluate (a hyperparameter overflowing, a matrix that
    // is not positive definite even with jitter): reject it with +inf so the line search
    // backtracks, unless it is where the segment starts or it keeps happening.
    g.setZero(n);
    ++iteration_;
    ++run_evaluations_;
    if (segment_evaluations_ == 0 || ++rejected_ > options_->max_rejected_steps) {
      error_ = std::current_exception();
    } else {
      last_rejection_ = e.what();
      ++total_rejected_;
      ++segment_evaluations_;
    }
    return HUGE_VAL;
  } catch (...) {
    error_ = std::current_exception();
    g.setZero(n);
    return HUGE_VAL;
  }
  rejected_ = 0;
  if (segment_evaluations_ == 0) segment_start_f_ = value;  // an engine evaluates its start first
  ++segment_evaluations_;
  g = options_->objective_scale * grad_;
  ++iteration_;
  ++run_evaluations_;
  if (first_) {
    initial_f_ = value;
    first_ = false;
  }
  if (value < best_f_) {
    best_f_ = value;
    best_x_ = x_;
  }
  if (callbacks_->progress) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    Progress p;
    p.iteration = iteration_;
    p.objective = value;
    p.best_objective = best_f_;
    p.gradient_norm = grad_.norm();
    p.seconds_per_iteration = elapsed / run_evaluations_;
    p.eta_seconds = p.seconds_per_iteration * (options_->max_iterations - iteration_);
    callbacks_->progress(p);
  }
  if (options_->stop_on_signal && SignalGuard::received()) signal_ = SignalGuard::received();
  return options_->objective_scale * value;
}

Summary drive(const Function& f, Eigen::VectorXd& x, const LbfgsOptions& options, const Callbacks& callbacks,
              long start_iteration, const SegmentRunner& run_segment) {
  std::optional<SignalGuard> guard;
  if (options.stop_on_signal) guard.emplace();
  Evaluator s(f, options, callbacks, start_iteration);
  s.best_x_ = x;

  Summary summary;
  summary.iterations = start_iteration;
  SegmentEnd end;
  bool stop = false;
  // Where the current engine run began: with segments, a signal keeps this state rather
  // than the best point so far, because only it resumes exactly (the L-BFGS memory is not
  // saved, and a fresh one from a mid-segment point takes other steps).
  Eigen::VectorXd run_start_x = x;
  long run_start_iteration = start_iteration;
  while (!stop && s.iteration_ < options.max_iterations) {
    long budget = options.max_iterations - s.iteration_;
    if (options.segment_length > 0)
      budget = std::min(budget, options.segment_length - s.iteration_ % options.segment_length);
    // The best point of THIS segment decides where the next one starts; reset the record
    // so that segment boundaries depend only on the point they start from.
    const double carried_f = s.best_f_;
    s.best_f_ = HUGE_VAL;
    const long before = s.iteration_;
    s.segment_evaluations_ = 0;
    s.segment_start_f_ = carried_f;
    run_start_x = s.best_x_;  // each segment starts at the best point so far
    run_start_iteration = before;
    end = run_segment(s, run_start_x, budget);
    ++summary.segments;
    if (s.best_f_ == HUGE_VAL) s.best_f_ = carried_f;  // nothing evaluated successfully
    if (s.stopped()) break;
    // The line search gives up now and then far from a minimum; a fresh L-BFGS run from the
    // best point usually goes on. Only a run that found nothing better stops training.
    // (Deterministic, so resumption stays exact.) "Better" than the value at the run's own
    // start point: the first run carries no earlier value (carried_f is +inf), and a first
    // run stuck at its start is not progress.
    if (end.line_search_gave_up && options.restart_on_failure &&
        s.best_f_ < std::min(carried_f, s.segment_start_f_)) {
      ++summary.restarts;
    } else if (!end.budget_spent) {
      stop = true;
    }
    if (s.iteration_ == before) stop = true;  // no progress possible
    if (options.checkpoint_every > 0 && callbacks.checkpoint && s.iteration_ % options.checkpoint_every == 0 &&
        s.iteration_ < options.max_iterations && !stop)
      callbacks.checkpoint(s.best_x_, s.iteration_, s.best_f_, CheckpointReason::Periodic);
  }
  x = s.best_x_;
  summary.nlopt_result = end.nlopt_code;
  summary.iterations = s.iteration_;
  summary.rejected_steps = s.total_rejected_;
  summary.initial_objective = s.initial_f_;
  summary.final_objective = s.best_f_;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.start_).count();
  if (s.error_) {
    summary.kind = Termination::ObjectiveError;
    summary.termination = "ERROR";
    try {
      std::rethrow_exception(s.error_);
    } catch (const NumericalError& e) {
      summary.kind = Termination::NumericalError;
      summary.termination = "NUMERICAL_ERROR";
      summary.message = e.what();
    } catch (const std::exception& e) {
      summary.message = e.what();
    }
    summary.message = "stopped by an error in the objective: " + summary.message;
  } else if (s.signal_) {
    summary.interrupted = true;
    summary.signal = s.signal_;
    summary.interrupted_at = s.iteration_;
    summary.kind = Termination::Signal;
    summary.termination = "SIGNAL";
    summary.message = std::string("stopped by ") +
                      (s.signal_ == SIGINT    ? "SIGINT"
                       : s.signal_ == SIGTERM ? "SIGTERM"
                                              : "signal " + std::to_string(s.signal_)) +
                      " at iteration " + std::to_string(s.iteration_);
    if (options.segment_length > 0 && run_start_iteration < s.iteration_) {
      // Back to where this engine run began, so that resuming repeats its iterations exactly.
      x = run_start_x;
      summary.iterations = run_start_iteration;
      summary.final_objective = s.segment_start_f_;
      summary.message += "; kept the state at iteration " + std::to_string(run_start_iteration) +
                         ", where the current segment began, so that --resume repeats an uninterrupted run exactly";
    } else if (options.segment_length == 0) {
      summary.message +=
          "; kept the best point so far (without segments a resumed run starts a fresh L-BFGS "
          "memory there, so it is not bit for bit the uninterrupted run)";
    }
    if (options.checkpoint_on_signal && callbacks.checkpoint)
      callbacks.checkpoint(x, summary.iterations, summary.final_objective, CheckpointReason::Signal);
  } else {
    summary.kind = end.kind;
    summary.termination = end.name;
    summary.message = end.message;
    if (s.rejected_ > 0)
      summary.message += "; the last " + std::to_string(s.rejected_) +
                         " trial point(s) could not be evaluated: " + s.last_rejection_;
    else if (s.total_rejected_ > 0)
      summary.message += "; last rejected trial point: " + s.last_rejection_;
    summary.converged = summary.kind == Termination::Converged;
  }
  return summary;
}

}  // namespace tclvm::optimise::detail
