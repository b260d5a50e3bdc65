#pragma once
// bench_fitc's clocks and counts: the time of one objective+gradient and of a training run
// (wall and process CPU), the FLOPs of one evaluation, the machine's DGEMM rate and the
// process's peak memory.
#include "model/latent_variable_model.h"
#include "optimise/train.h"

namespace tclvm::bench_fitc {

// `iterations` L-BFGS evaluations of m, timed: the summary, wall and process CPU seconds.
struct TimedTraining {
  optimise::Summary summary;
  double wall_s, cpu_s;
};
TimedTraining timed_train(model::LatentVariableModel& m, long iterations);

// Median wall time of one objective+gradient; cpu_ms gets the process CPU time per
// evaluation (all threads), which tells how much of the wall time a loaded machine took.
// Without the warm-up the first evaluation is timed (allocations and kernel compilation
// included): the largest scaling sizes, where one evaluation takes minutes.
double median_eval_ms(model::LatentVariableModel& m, int reps, double* cpu_ms = nullptr, bool warm_up = true);

// FLOPs of one FITC objective+gradient as the fused passes do it, per data row: v = L^-1 k
// and G = L^-T r (triangular, M^2 each), A^-1 v (2 M^2), the symmetric VLV and VwV (M^2
// each), VLY, c^T v, (V alpha) alpha (2 M D each), the cross block and its contraction
// (about 7 M q); the M x M algebra on the host (a few M^3) besides.
double fitc_flops(double N, double M, double D, double q);

// GFLOP/s of a 1024^3 DGEMM on two threads (Eigen, one half of C each): the machine's
// double-precision rate to hold the FITC rates against, measured in the same run.
double two_core_dgemm_gflops();

// The process's peak resident memory so far.
double peak_rss_mib();

}  // namespace tclvm::bench_fitc
