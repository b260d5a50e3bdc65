#include "bench_fitc/timing.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <thread>
#include <vector>

namespace tclvm::bench_fitc {

using Clock = std::chrono::steady_clock;

namespace {
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
}  // namespace

TimedTraining timed_train(model::LatentVariableModel& m, long iterations) {
  optimise::TrainOptions o;
  o.lbfgs.max_iterations = iterations;
  o.lbfgs.stop_on_signal = false;
  const auto a = Clock::now();
  const double c0 = cpu_seconds();
  TimedTraining t{optimise::train(m, o), 0, 0};
  t.wall_s = std::chrono::duration<double>(Clock::now() - a).count();
  t.cpu_s = cpu_seconds() - c0;
  return t;
}

double median_eval_ms(model::LatentVariableModel& m, int reps, double* cpu_ms, bool warm_up) {
  Eigen::VectorXd t = m.params(), g;
  if (warm_up) m.objective(t, &g);  // allocations, kernel compilation
  std::vector<double> ms;
  const double c0 = cpu_seconds();
  for (int r = 0; r < reps; ++r) {
    const auto a = Clock::now();
    m.objective(t, &g);
    m.backend().finish();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  if (cpu_ms) *cpu_ms = 1e3 * (cpu_seconds() - c0) / reps;
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

double fitc_flops(double N, double M, double D, double q) {
  return N * (6 * M * M + 6 * M * D + 7 * M * q) + 5 * M * M * M;
}

double two_core_dgemm_gflops() {
  const Eigen::Index n = 1024;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n), B = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd C(n, n);
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const auto a = Clock::now();
    std::thread t([&] { C.leftCols(n / 2).noalias() = A * B.leftCols(n / 2); });
    C.rightCols(n - n / 2).noalias() = A * B.rightCols(n - n / 2);
    t.join();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - a).count());
  }
  return 2.0 * n * n * n / best / 1e9;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace tclvm::bench_fitc
