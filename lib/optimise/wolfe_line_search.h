#pragma once
// A line search along a descent direction that ends at a point meeting the strong Wolfe
// conditions (Nocedal & Wright, Numerical Optimization, 2nd ed., algorithms 3.5 and 3.6:
// bracketing by expansion, then zoom), with cubic interpolation kept inside the bracket.
// phi(alpha) is the objective at x + alpha d, phi' its derivative g(x + alpha d)' d. A value
// that is not finite (a trial point the objective could not evaluate, answered +inf) counts
// as too far: the bracket's far end comes back to it, cut by 10 rather than halved, so that
// a step far out of the objective's domain returns within a few evaluations.
#include <functional>

namespace tclvm::optimise {

// Sufficient decrease (c1) and curvature (c2) constants: L-BFGS's usual ones (N&W sec. 3.1).
inline constexpr double kWolfeC1 = 1e-4;
inline constexpr double kWolfeC2 = 0.9;

struct LineSearch {
  enum class Outcome {
    Accepted,  // alpha meets the strong Wolfe conditions; it was the last point evaluated
    Failed,    // the bracket shrank to round-off (or 100 zoom trials) without such a point
    Budget,    // max_evaluations spent first
    Stopped,   // stopped() said so after an evaluation
  };
  Outcome outcome = Outcome::Failed;
  double alpha = 0, phi = 0, dphi = 0;  // the last point evaluated
  long evaluations = 0;
};

// Evaluates phi(alpha), writing phi'(alpha) to dphi (ignored where the value is not finite).
using LinePhi = std::function<double(double alpha, double& dphi)>;

// phi0 = phi(0) and dphi0 = phi'(0) < 0 (checked: tclvm::Error otherwise), alpha0 > 0 the first
// trial. min_width: the bracket width (in alpha) below which the steps no longer change the
// point (the caller knows |x| and |d|); at most max_evaluations calls of phi.
LineSearch strong_wolfe_search(const LinePhi& phi, double phi0, double dphi0, double alpha0, double min_width,
                               long max_evaluations, const std::function<bool()>& stopped);

}  // namespace tclvm::optimise
