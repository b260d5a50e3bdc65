#pragma once
// The own L-BFGS engine, over Eigen vectors, for parameter vectors of any length (NLopt's
// stops at kMaxLbfgsParameters, lbfgs.h): Nocedal & Wright's two-loop recursion (alg. 7.4)
// with options.memory pairs and the initial Hessian gamma I, gamma = s'y / y'y of the
// newest pair; a strong Wolfe line search (wolfe_line_search.h) whose first trial is the
// unit step, except at a run's start (no pairs yet), where the steepest-descent step is cut
// to length 1 at most. A pair whose curvature s'y is not positive is not stored (strong
// Wolfe steps give s'y > 0 but for round-off). One run per segment (lbfgs_driver.h), ending
// as NLopt's would where NLopt has the outcome (MAXEVAL_REACHED, FTOL_REACHED,
// XTOL_REACHED, SUCCESS at a zero gradient) and LINE_SEARCH_FAILED where the line search
// finds no strong Wolfe point (as NLopt's FAILURE / ROUNDOFF_LIMITED, a stall that may restart).
#include "optimise/lbfgs_driver.h"

namespace tclvm::optimise::detail {

SegmentRunner eigen_segments(const LbfgsOptions& options);

}  // namespace tclvm::optimise::detail
