// bench_fitc: the Table 1 workload (CMU-35 training set: N = 2613, D = 59, q = 3, M = 100
// tied inducing points, FITC, RBF + bias + white): median time of one objective+gradient
// per backend, each without its fused FITC row passes (the unfused stages: before) and with
// them (after), beside the first row's time as a ratio, with the FLOPs of one evaluation,
// the rate they run at and a 2-core DGEMM measured in the same run; then wall time of L-BFGS
// training; then the scaling sizes (--sizes, default N in {1e4, 1e5} at M = 100 and 500;
// the data tiled with noise) on --scaling-device, each in a child process so its peak
// memory is its own.
// The steps live in bench_fitc/: flags, workload (data and model), timing (clocks and
// counts), runs (devices, training, scaling).
#include <cstdio>

#include "bench_fitc/flags.h"
#include "bench_fitc/runs.h"
#include "bench_fitc/workload.h"

using namespace tclvm;

int main(int argc, char** argv) {
  try {
    bench_fitc::Flags f;
    if (auto stop = bench_fitc::parse_flags(argc, argv, f)) return *stop;
    const bench_fitc::Workload w = bench_fitc::load_workload(f.data);
    const std::string fastest = bench_fitc::time_devices(w, f);
    bench_fitc::time_training(w, f, fastest);
    bench_fitc::run_scaling(w, f, fastest);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_fitc: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
