#pragma once
// The three parts of a bench_fitc run: the per-device timings of one objective+gradient
// (unfused and fused), the timed L-BFGS run, and the scaling runs.
#include <string>

#include "bench_fitc/flags.h"
#include "bench_fitc/workload.h"

namespace tclvm::bench_fitc {

// The table of median times per device, with the FLOPs and the DGEMM rate above it.
// Returns the spec of the fastest row ("" when no device was available).
std::string time_devices(const Workload& w, const Flags& flags);

// --iterations L-BFGS iterations on --train-device, else on `fastest`; nothing at 0.
void time_training(const Workload& w, const Flags& flags, const std::string& fastest);

// Every --sizes entry on each --scaling-device (else `fastest`), each in a child process so
// that its peak memory is its own; nothing with --no-scaling or no device.
void run_scaling(const Workload& w, const Flags& flags, const std::string& fastest);

}  // namespace tclvm::bench_fitc
