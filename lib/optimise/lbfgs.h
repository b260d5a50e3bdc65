#pragma once
// L-BFGS training over a packed parameter vector, with progress reports, periodic
// checkpoints, clean stops on SIGINT/SIGTERM and exact resumption. Two engines run the
// steps (LbfgsEngine): NLopt's LD_LBFGS, and our own over Eigen vectors (lbfgs_eigen.h) for
// vectors longer than NLopt can take (kMaxLbfgsParameters); lbfgs_driver.h is what they
// share (segments, checkpoints, signals, the checked and counted evaluation).
//
// An "iteration" here is one objective-plus-gradient evaluation: NLopt limits evaluations
// (maxeval), not line-search iterations; L-BFGS mostly spends one evaluation per step.
//
// Exact resumption: NLopt keeps its L-BFGS memory private, so it cannot be saved (and the
// own engine does as NLopt does, so that both keep one contract). The run
// is therefore cut into segments of `segment_length` evaluations, each a fresh NLopt run
// starting from the best point of the previous one. A checkpoint written at a segment
// boundary holds everything the rest of the run depends on (the point and the evaluation
// count), so resuming from it gives exactly the iterates of an uninterrupted run with the
// same segment length. On a signal the run goes back to where its current segment began
// (up to segment_length evaluations are done again after --resume), so an interrupted and
// resumed run is exactly the uninterrupted one; without segments (segment_length 0) it
// keeps the best point, and resuming starts a fresh L-BFGS memory there.
#include <Eigen/Dense>
#include <functional>
#include <string>

#include "util/enum_names.h"

namespace tclvm::optimise {

// Which L-BFGS takes the steps. Auto: NLopt up to kMaxLbfgsParameters, the own one above
// (the summary's message says when that happened).
enum class LbfgsEngine { Auto, Nlopt, Eigen };
inline constexpr Names<LbfgsEngine, 3> kLbfgsEngineNames{
    {{LbfgsEngine::Auto, "auto"}, {LbfgsEngine::Nlopt, "nlopt"}, {LbfgsEngine::Eigen, "eigen"}}};
// tclvm::Error "<where> 'text': accepted auto, nlopt, eigen".
LbfgsEngine parse_lbfgs_engine(const std::string& text, const std::string& where);
std::string to_string(LbfgsEngine engine);
// The engine that runs n parameters: Auto resolved, never Auto.
LbfgsEngine resolve_engine(LbfgsEngine engine, Eigen::Index n);

struct LbfgsOptions {
  LbfgsEngine engine = LbfgsEngine::Auto;
  long max_iterations = 1000;   // total evaluations of the run, counting earlier segments
  // The tolerances as NLopt defines them (both engines): a step that changes the objective
  // the optimiser sees by less than ftol_abs, or by less than ftol_rel times its mean
  // magnitude, or changes every parameter by less than xtol_rel times its magnitude, ends
  // the run as converged.
  double ftol_rel = 0;          // relative objective tolerance (0: off)
  double ftol_abs = 0;          // absolute objective tolerance (0: off)
  double xtol_rel = 0;          // relative parameter tolerance (0: off)
  int memory = 10;              // L-BFGS vector storage
  long segment_length = 0;      // evaluations per L-BFGS run; 0: one run (no restarts)
  long checkpoint_every = 0;    // checkpoint at every segment boundary that is a multiple (0: never)
  bool checkpoint_on_signal = true;
  bool stop_on_signal = true;   // install SIGINT/SIGTERM handlers during the run
  // A trial point where the objective throws tclvm::Error is answered with +inf so the
  // line search backtracks; this many in a row (or one at a segment's start) stop the run.
  long max_rejected_steps = 20;
  // When the line search gives up (NLopt's FAILURE, ROUNDOFF_LIMITED; the own engine's
  // LINE_SEARCH_FAILED) after improving on its starting point, start a fresh L-BFGS run
  // from the best point instead of stopping.
  bool restart_on_failure = true;
  // The engine sees scale * f (and its gradient); reports, checkpoints and the summary use f.
  // L-BFGS's first step after each (re)start is a steepest-descent step whose length
  // grows with |grad f|: an objective of order N D (1e5 here) sends it to absurd points.
  double objective_scale = 1.0;

  // Throws tclvm::Error naming the field, its value and the accepted range.
  void validate() const;
};

struct Progress {
  long iteration;           // evaluations so far (this one included)
  double objective;         // value at this evaluation
  double best_objective;    // best value so far
  double gradient_norm;     // Euclidean norm of the gradient at this evaluation
  double seconds_per_iteration;  // mean over this run
  double eta_seconds;       // to max_iterations at the current rate
};

enum class CheckpointReason { Periodic, Signal, Final };

// One accepted line-search step of the own engine, in the units it minimises (scale * f):
// phi(alpha) = f(x + alpha d). The strong Wolfe conditions it promises are
// phi(alpha) <= phi(0) + c1 alpha phi'(0) and |phi'(alpha)| <= c2 |phi'(0)| (lbfgs_eigen.h).
struct LineSearchStep {
  long iteration;       // the evaluation that was accepted
  double alpha;
  double phi0, dphi0;   // value and directional derivative at the step's start
  double phi, dphi;     // at the accepted point
};

struct Callbacks {
  // After every evaluation; may call SignalGuard-visible raise() to interrupt.
  std::function<void(const Progress&)> progress;
  // After every accepted step of the own engine (NLopt does not show its steps).
  std::function<void(const LineSearchStep&)> step;
  // x is the best point so far, iteration the evaluations done; state to save alongside.
  std::function<void(const Eigen::VectorXd& x, long iteration, double objective,
                     CheckpointReason reason)> checkpoint;
};

// Why minimise_lbfgs stopped, for code to act on (Summary::termination names the same
// outcome for people and model files, in NLopt's words where NLopt has one).
enum class Termination {
  Converged,       // a tolerance or the stop value was reached
  IterationLimit,  // max_iterations evaluations, or NLopt's time limit
  Stalled,         // the engine could go no further (round-off, a failed line search, a forced stop)
  Signal,          // SIGINT / SIGTERM
  NumericalError,  // the objective threw NumericalError (a Cholesky that failed, a NaN)
  ObjectiveError,  // the objective threw another error
  OptimiserError,  // NLopt rejected its arguments or ran out of memory
};
// The outcome of an NLopt result code (nlopt_result enum values -5..6).
Termination termination_of(int nlopt_code);

struct Summary {
  int nlopt_result = 0;       // last NLopt result code (nlopt_result), or 0 if NLopt did not run
  LbfgsEngine engine = LbfgsEngine::Nlopt;  // the one that ran (never Auto)
  Termination kind = Termination::IterationLimit;
  // "MAXEVAL_REACHED", "FTOL_REACHED", "SIGNAL", "NUMERICAL_ERROR", "LINE_SEARCH_FAILED", ...
  std::string termination;
  std::string message;        // one sentence for a person
  bool converged = false;     // stopped on a tolerance
  bool interrupted = false;   // stopped by SIGINT/SIGTERM
  int signal = 0;
  long interrupted_at = 0;    // evaluations done when the signal came
  // Total evaluations (earlier segments included) of the state left in x. After a signal
  // with segment_length > 0 this is where the interrupted segment began (x is its start
  // point), so that resuming repeats the uninterrupted run's iterates exactly.
  long iterations = 0;
  long segments = 0;
  long restarts = 0;          // fresh L-BFGS runs after a line-search failure
  long rejected_steps = 0;    // trial points answered with +inf (see max_rejected_steps)
  double initial_objective = 0, final_objective = 0;
  double seconds = 0;
  std::string brief_report() const;
  // Training failed in the objective: the model left is not a trained one.
  bool objective_failed() const { return kind == Termination::NumericalError || kind == Termination::ObjectiveError; }
};

// Message for every NLopt result code (nlopt_result enum values -5..6).
std::string nlopt_result_message(int code);
std::string nlopt_result_name(int code);

using Function = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;

// The most parameters NLopt's L-BFGS (Luksan's PLIS, NLopt 2.7) handles: it starts its
// restart counter at -(999 n) in an int, which overflows beyond this, and then gives up
// (FAILURE) after the first evaluation. The NLopt engine refuses more, saying so; Auto
// takes the own engine there.
constexpr Eigen::Index kMaxLbfgsParameters = 2147483647 / 999;

// Minimises f from x (overwritten by the best point found). start_iteration is the number
// of evaluations already done (from a checkpoint). A tclvm::Error thrown by f (e.g. a
// NumericalError) stops the run; the summary says so and x holds the best point before it.
// Non-finite values or gradients are turned into a NumericalError naming the iteration.
// Throws tclvm::Error for more than kMaxLbfgsParameters parameters with engine Nlopt.
Summary minimise_lbfgs(const Function& f, Eigen::VectorXd& x, const LbfgsOptions& options,
                       const Callbacks& callbacks = {}, long start_iteration = 0);

}  // namespace tclvm::optimise
