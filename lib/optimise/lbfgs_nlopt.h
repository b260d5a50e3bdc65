#pragma once
// The NLopt engine (LD_LBFGS, Luksan's PLIS): one NLopt run per segment (lbfgs_driver.h).
// Its result codes' names, messages and outcomes are declared in lbfgs.h.
#include "optimise/lbfgs_driver.h"

namespace tclvm::optimise::detail {

// Runs of NLopt's L-BFGS with the options' memory and tolerances (at most
// kMaxLbfgsParameters parameters: the caller checks).
SegmentRunner nlopt_segments(const LbfgsOptions& options);

// How a segment ended with NLopt result code `code` (an nlopt_result): its name, message and
// outcome, whether the budget was spent and whether the line search gave up. The own engine
// ends in these words where NLopt has the outcome.
SegmentEnd segment_end_of(int code);

}  // namespace tclvm::optimise::detail
