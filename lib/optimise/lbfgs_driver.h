#pragma once
// What both L-BFGS engines share (lbfgs.h's contract, one place for it): the evaluation
// that checks the objective's answer, counts it, rejects a trial point the objective cannot
// evaluate, reports progress and watches for signals; and the run around the engine's
// fresh L-BFGS runs (segments), with the restarts after a failed line search, the
// checkpoints, the roll-back on a signal and the summary. An engine only takes steps.
#include <Eigen/Dense>
#include <chrono>
#include <exception>
#include <functional>
#include <string>

#include "optimise/lbfgs.h"

namespace tclvm::optimise::detail {

class Evaluator;

// How an engine's run (one segment) ended; ignored after an error or a signal, which the
// evaluator holds.
struct SegmentEnd {
  bool budget_spent = false;         // its evaluations ran out: the next segment goes on
  bool line_search_gave_up = false;  // restart_on_failure may start a fresh run
  Termination kind = Termination::Stalled;
  std::string name;     // Summary::termination
  std::string message;  // Summary::message
  int nlopt_code = 0;   // Summary::nlopt_result (0 for the own engine)
};

// One fresh L-BFGS run of an engine from x0, for at most `budget` evaluations, each through
// the evaluator; returns at once when evaluator.stopped().
using SegmentRunner = std::function<SegmentEnd(Evaluator& evaluate, const Eigen::VectorXd& x0, long budget)>;

// The state of one minimise_lbfgs call that the evaluations update.
class Evaluator {
 public:
  Evaluator(const Function& f, const LbfgsOptions& options, const Callbacks& callbacks, long start_iteration);

  // The objective the engine minimises (options.objective_scale * f) at x, its gradient in
  // g. A trial point where f throws tclvm::Error is answered +inf (g zero) so that the line
  // search backtracks, unless it is the segment's first or one too many in a row; once
  // stopped (stopped()), answers +inf without evaluating or counting.
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g);
  // An error or a signal: the engine must return at once.
  bool stopped() const { return error_ || signal_; }
  long iteration() const { return iteration_; }  // total evaluations, earlier segments included
  const Callbacks& callbacks() const { return *callbacks_; }

 private:
  friend Summary drive(const Function&, Eigen::VectorXd&, const LbfgsOptions&, const Callbacks&, long,
                       const SegmentRunner&);
  const Function* f_;
  const LbfgsOptions* options_;
  const Callbacks* callbacks_;
  Eigen::VectorXd x_, grad_, best_x_;
  double best_f_ = HUGE_VAL;
  long iteration_ = 0;            // total evaluations
  long run_evaluations_ = 0;      // evaluations in this call (for the rate)
  std::chrono::steady_clock::time_point start_;
  std::exception_ptr error_;
  int signal_ = 0;
  long rejected_ = 0;             // consecutive rejected trial points
  long total_rejected_ = 0;
  long segment_evaluations_ = 0;  // in the current engine run
  std::string last_rejection_;
  bool first_ = true;
  double initial_f_ = 0;
  double segment_start_f_ = HUGE_VAL;  // value at the point the current engine run started from
};

// minimise_lbfgs's run with an engine's segments (arguments checked by the caller).
Summary drive(const Function& f, Eigen::VectorXd& x, const LbfgsOptions& options, const Callbacks& callbacks,
              long start_iteration, const SegmentRunner& run_segment);

// NLopt's test of a tolerance on one changing value (nlopt-util's relstop): |new - old| below
// abs_tol, or below rel_tol times their mean magnitude, or unchanged with rel_tol > 0.
bool within_tolerance(double old_value, double new_value, double rel_tol, double abs_tol);

}  // namespace tclvm::optimise::detail
