#include "bench_fitc/runs.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "bench_fitc/device_peak.h"
#include "bench_fitc/timing.h"
#include "common/backends.h"
#include "compute/make_backend.h"
#include "model/device_choice.h"

namespace tclvm::bench_fitc {

namespace {

// TCLVM_FITC_TUNING while one backend is timed: the user's setting with fused=0 or fused=1
// appended (the last word wins), and the user's setting again afterwards.
class FusedSetting {
 public:
  FusedSetting() : had_(std::getenv("TCLVM_FITC_TUNING") != nullptr), user_(had_ ? std::getenv("TCLVM_FITC_TUNING") : "") {}
  void set(bool fused) { setenv("TCLVM_FITC_TUNING", (user_ + (fused ? " fused=1" : " fused=0")).c_str(), 1); }
  ~FusedSetting() {
    if (had_) setenv("TCLVM_FITC_TUNING", user_.c_str(), 1);
    else unsetenv("TCLVM_FITC_TUNING");
  }

 private:
  bool had_;
  std::string user_;
};

// The rows printed so far: the first one's time (what the ratios divide by) and the fastest.
struct Rows {
  explicit Rows(double flops_per_evaluation) : flops(flops_per_evaluation) {}
  double flops, first_ms = 0, best_ms = 1e300;
  std::string fastest;
  void add(const std::string& label, const std::string& spec, double ms, double cpu_ms) {
    if (first_ms == 0) first_ms = ms;
    std::printf("  %-36s %9.2f %9.2f %7.2f %8.1f\n", label.c_str(), ms, cpu_ms, ms / first_ms, flops / ms / 1e6);
    if (ms < best_ms) best_ms = ms, fastest = spec;
  }
};

// One --device entry: unfused then fused, or for "default" what a command gets without
// --device ($TCLVM_DEVICE, else auto) with the user's settings, so that a comparison can
// name the device users get.
void time_device(std::string spec, const Eigen::MatrixXd& Y, int reps, Rows& rows) {
  const bool is_default = spec == "default";
  if (is_default) spec = compute::default_backend_choice().spec;
  FusedSetting tuning;
  for (int fused = is_default ? 1 : 0; fused <= 1; ++fused) {
    if (!is_default) tuning.set(fused);
    std::string why;
    std::unique_ptr<compute::Backend> b = experiments::available_backend(spec, why);
    if (!b) {
      std::printf("  %-36s unavailable: %s\n", spec.c_str(), why.c_str());
      return;
    }
    auto m = std::make_unique<model::LatentVariableModel>(*b, table1_config(100), Y, model::Normalisation{});
    // The default is auto: the model goes to the device auto picks for it (and says why).
    if (is_default)
      if (const auto placed = model::place_on_fastest_device("", b, m); placed.automatic)
        std::printf("  (default: %s)\n", placed.reason.c_str());
    double cpu_ms = 0;
    const double ms = median_eval_ms(*m, reps, &cpu_ms);
    rows.add(is_default ? "default: " + b->name() : b->name() + (fused ? " fused" : " unfused"), spec, ms, cpu_ms);
  }
}

// One scaling size, in the child process: its timing, then (with --scaling-iterations) its
// training; a failure is a line of the report, not the end of the run.
void scaling_run(const std::string& dev, const Eigen::MatrixXd& Y, long N, long M, long iterations) {
  try {
    auto b = compute::make_backend(dev);
    model::LatentVariableModel m(*b, table1_config(M), tile(Y, N, 7), {});
    double cpu_ms = 0;
    const bool huge = N >= 1000000;  // one evaluation, the first: minutes each
    const double ms = median_eval_ms(m, huge ? 1 : N >= 100000 ? 3 : 5, &cpu_ms, !huge);
    std::printf("  N = %7ld  M = %3ld  %9.1f ms per objective+gradient (CPU %9.1f ms)  peak memory %7.1f MiB%s\n", N,
                M, ms, cpu_ms, peak_rss_mib(), huge ? "  (one evaluation, no warm-up)" : "");
    if (iterations > 0) {
      std::fflush(stdout);
      const TimedTraining t = timed_train(m, iterations);
      std::printf("  N = %7ld  M = %3ld  trained %ld L-BFGS iterations (%s: %s) in %.1f s wall, %.1f s CPU; "
                  "peak memory with the optimiser %7.1f MiB\n",
                  N, M, t.summary.iterations, t.summary.termination.c_str(), t.summary.message.c_str(), t.wall_s,
                  t.cpu_s, peak_rss_mib());
    }
  } catch (const std::exception& e) {
    std::printf("  N = %7ld  M = %3ld  failed: %s\n", N, M, e.what());
  }
  std::fflush(stdout);
}

}  // namespace

std::string time_devices(const Workload& w, const Flags& f) {
  Rows rows(fitc_flops(w.Y.rows(), 100, w.Y.cols(), 3));
  std::printf("one evaluation: %.3g FLOP; 2-core DGEMM (Eigen, 1024^3) here now: %.1f GFLOP/s\n", rows.flops,
              two_core_dgemm_gflops());
  // The OpenCL device's own limit (PoCL compiles for this CPU's vector units, the portable
  // build's Eigen does not), when OpenCL is timed: the first OpenCL spec, else for `default`
  // the first OpenCL device (auto may pick it).
  double peak = 0;
  for (const std::string& spec : f.devices) {
    if (spec.rfind("opencl", 0) != 0 && spec != "default") continue;
    std::string why;
    peak = opencl_fma_peak_gflops(spec == "default" ? "opencl" : spec, why);
    if (peak > 0)
      std::printf("OpenCL device FMA peak (16 independent double8 FMA chains per compute unit) here now: %.1f GFLOP/s\n",
                  peak);
    break;
  }
  std::printf("  %-36s %9s %9s %7s %8s\n", "device", "wall ms", "CPU ms", "ratio", "GFLOP/s");
  for (const std::string& spec : f.devices) time_device(spec, w.Y, f.reps, rows);
  std::printf("  (wall: median of %d; CPU: process CPU time per evaluation, all threads; ratio: wall / the first "
              "row's; a shared machine: compare ratios within this run)\n",
              f.reps);
  if (peak > 0)
    std::printf("  fastest: %.1f GFLOP/s, %.0f %% of the OpenCL device's FMA peak\n", rows.flops / rows.best_ms / 1e6,
                100.0 * rows.flops / rows.best_ms / 1e6 / peak);
  return rows.fastest;
}

void time_training(const Workload& w, const Flags& f, const std::string& fastest) {
  if (f.iterations <= 0 || fastest.empty()) return;
  auto b = compute::make_backend(f.train_device.empty() ? fastest : f.train_device);
  model::LatentVariableModel m(*b, table1_config(100), w.Y, {});
  const TimedTraining t = timed_train(m, f.iterations);
  const optimise::Summary& s = t.summary;
  std::printf("  L-BFGS on %s: %ld iterations in %.2f s wall, %.2f s CPU (%.2f ms/iteration); %s, objective %.2f -> %.2f\n",
              b->name().c_str(), s.iterations, t.wall_s, t.cpu_s, 1e3 * t.wall_s / std::max<long>(s.iterations, 1),
              s.termination.c_str(), s.initial_objective, s.final_objective);
}

void run_scaling(const Workload& w, const Flags& f, const std::string& fastest) {
  if (f.no_scaling || fastest.empty()) return;
  for (const std::string& dev : f.scaling_devices.empty() ? std::vector<std::string>{fastest} : f.scaling_devices) {
    std::printf("scaling (%s, data tiled with N(0, 0.05^2) noise; each run in its own process):\n", dev.c_str());
    for (const auto& [N, M] : f.sizes) {
      std::fflush(stdout);
      const pid_t pid = fork();
      if (pid == 0) {
        scaling_run(dev, w.Y, N, M, f.scaling_iterations);
        _exit(0);
      }
      int st = 0;
      waitpid(pid, &st, 0);
      if (!WIFEXITED(st))  // e.g. killed for memory: say so rather than print nothing
        std::printf("  N = %7ld  M = %3ld  failed: the run ended by signal %d\n", N, M,
                    WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    }
  }
}

}  // namespace tclvm::bench_fitc
