// bench_fitc: the Table 1 workload (CMU-35 training set: N = 2613, D = 59, q = 3, M = 100
// tied inducing points, FITC, RBF + bias + white): median time of one objective+gradient
// per backend, each without its fused FITC row passes (the unfused stages: before) and with
// them (after), beside the first row's time as a ratio, with the FLOPs of one evaluation,
// the rate they run at and a 2-core DGEMM measured in the same run; then wall time of L-BFGS
// training; then the scaling sizes (--sizes, default N in {1e4, 1e5} at M = 100 and 500;
// the data tiled with noise) on --scaling-device, each in a child process so its peak
// memory is its own.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>
#include <ctime>

#include "common/backends.h"
#include "compute/make_backend.h"
#include "model/device_choice.h"
#include "data/cmu35.h"
#include "data/data_source.h"
#include "data/normalisation.h"
#include "model/latent_variable_model.h"
#include "optimise/train.h"
#include "util/error.h"

namespace po = boost::program_options;
using namespace tclvm;
using Clock = std::chrono::steady_clock;

namespace {

// A stand-in of the CMU shape when there is no data: smooth functions of a 3-D walk-like
// latent path plus noise, normalised.
Eigen::MatrixXd generated(long N, long D, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd W(4, D);
  for (long i = 0; i < W.size(); ++i) W.data()[i] = n(rng);
  Eigen::MatrixXd Y(N, D);
  for (long i = 0; i < N; ++i) {
    const double t = 0.2 * i;
    Eigen::RowVector4d z(std::cos(t), std::sin(t), std::cos(2 * t), 0.01 * (i % 100));
    Y.row(i) = (z * W).array().sin();
    for (long d = 0; d < D; ++d) Y(i, d) += 0.05 * n(rng);
  }
  return Y;
}

Eigen::MatrixXd tile(const Eigen::MatrixXd& Y, long N, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 0.05);
  Eigen::MatrixXd T(N, Y.cols());
  for (long i = 0; i < N; ++i)
    for (long d = 0; d < Y.cols(); ++d) T(i, d) = Y(i % Y.rows(), d) + n(rng);
  return T;
}

model::ModelConfig table1_config(long M) {
  model::ModelConfig c;
  c.latent_dim = 3;
  c.inducing = M;
  c.mapping.approx = model::Approximation::Fitc;
  return c;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// `iterations` L-BFGS evaluations of m, timed: the summary, wall and process CPU seconds.
struct TimedTraining {
  optimise::Summary summary;
  double wall_s, cpu_s;
};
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

// Median wall time of one objective+gradient; cpu_ms gets the process CPU time per
// evaluation (all threads), which tells how much of the wall time a loaded machine took.
// Without the warm-up the first evaluation is timed (allocations and kernel compilation
// included): the largest scaling sizes, where one evaluation takes minutes.
double median_eval_ms(model::LatentVariableModel& m, int reps, double* cpu_ms = nullptr, bool warm_up = true) {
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

// FLOPs of one FITC objective+gradient as the fused passes do it, per data row: v = L^-1 k
// and G = L^-T r (triangular, M^2 each), A^-1 v (2 M^2), the symmetric VLV and VwV (M^2
// each), VLY, c^T v, (V alpha) alpha (2 M D each), the cross block and its contraction
// (about 7 M q); the M x M algebra on the host (a few M^3) besides.
double fitc_flops(double N, double M, double D, double q) {
  return N * (6 * M * M + 6 * M * D + 7 * M * q) + 5 * M * M * M;
}

// GFLOP/s of a 1024^3 DGEMM on two threads (Eigen, one half of C each): the machine's
// double-precision rate to hold the FITC rates against, measured in the same run.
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

// A comma-separated list; an empty entry is an error naming the flag.
std::vector<std::string> split(const std::string& list, const char* flag) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw Error(std::string(flag) + ": empty entry in '" + list + "'");
    out.push_back(item);
  }
  if (out.empty()) throw Error(std::string(flag) + ": empty list");
  return out;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts("bench_fitc: FITC objective+gradient timings");
  std::string data, devices = "cpu,opencl", train_device, sizes = "10000:100,10000:500,100000:100,100000:500",
                    scaling_devices;
  int reps = 30;
  long iterations = 1000, scaling_iterations = 0;
  bool no_scaling = false;
  opts.add_options()("help,h", "this help")
      ("data", po::value(&data), "CMU-35 folder (default $TCLVM_DATA, else a generated stand-in)")
      ("device", po::value(&devices)->default_value(devices),
       "comma-separated device specs to time: cpu | opencl | opencl:PLATFORM:DEVICE | default (the device a "
       "command gets without --device, timed as it comes)")
      ("reps", po::value(&reps)->default_value(reps), "evaluations per median")
      ("iterations", po::value(&iterations)->default_value(iterations), "L-BFGS iterations to time (0: skip)")
      ("train-device", po::value(&train_device), "device spec for the L-BFGS run (default: the faster of --device)")
      ("no-scaling", po::bool_switch(&no_scaling), "skip the scaling runs")
      ("sizes", po::value(&sizes)->default_value(sizes), "scaling runs: comma-separated N:M (e.g. 1000000:500)")
      ("scaling-device", po::value(&scaling_devices), "comma-separated device specs for the scaling runs (default: the fastest timed)")
      ("scaling-iterations", po::value(&scaling_iterations)->default_value(scaling_iterations),
       "L-BFGS iterations to train in each scaling run after its timing (0: none), so that its peak memory "
       "includes the optimiser's");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "bench_fitc: " << e.what() << "\n" << opts;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  try {
    Eigen::MatrixXd Y;
    std::string source;
    if (auto dir = data::resolve_cmu35_dir(vm.count("data") ? std::optional<std::string>(data) : std::nullopt)) {
      const Eigen::MatrixXd raw = data::load_cmu35(*dir, data::cmu35_training_trials()).concatenate().Y;
      Y = data::Normalisation::fit(raw).apply(raw);
      source = "CMU-35 training set";
    } else {
      Y = data::Normalisation::fit(generated(2613, 59, 1)).apply(generated(2613, 59, 1));
      source = "generated stand-in";
    }
    std::printf("workload: %s, N = %ld, D = %ld, q = 3, M = 100 tied, FITC, rbf+bias+white\n", source.c_str(),
                static_cast<long>(Y.rows()), static_cast<long>(Y.cols()));
    const std::vector<std::string> list = split(devices, "--device");
    std::vector<std::pair<long, long>> scaling;  // (N, M)
    for (const std::string& nm : split(sizes, "--sizes")) {
      const auto colon = nm.find(':');
      char* end = nullptr;
      const long N = colon == std::string::npos ? 0 : std::strtol(nm.c_str(), &end, 10);
      const bool n_ok = end == nm.c_str() + colon;
      const long M = n_ok ? std::strtol(nm.c_str() + colon + 1, &end, 10) : 0;
      if (!n_ok || *end || N < 1 || M < 1)
        throw Error("--sizes: '" + nm + "' is not N:M with two positive integers (e.g. 1000000:500)");
      scaling.emplace_back(N, M);
    }
    std::string fastest;
    double best = 1e300, first_ms = 0;
    const double flops = fitc_flops(Y.rows(), 100, Y.cols(), 3);
    std::printf("one evaluation: %.3g FLOP; 2-core DGEMM (Eigen, 1024^3) here now: %.1f GFLOP/s\n", flops,
                two_core_dgemm_gflops());
    std::printf("  %-36s %9s %9s %7s %8s\n", "device", "wall ms", "CPU ms", "ratio", "GFLOP/s");
    const char* user_env = std::getenv("TCLVM_FITC_TUNING");
    const std::string user_tuning = user_env ? user_env : "";
    for (auto spec : list) {
      // "default": what a command gets without --device ($TCLVM_DEVICE, else auto),
      // with the user's settings, so that a comparison can name the device users get.
      const bool is_default = spec == "default";
      if (is_default) spec = compute::default_backend_choice().spec;
      // Every other backend twice: the unfused stages (before), then its fused FITC row passes.
      for (int fused = is_default ? 1 : 0; fused <= 1; ++fused) {
        if (!is_default) setenv("TCLVM_FITC_TUNING", (user_tuning + (fused ? " fused=1" : " fused=0")).c_str(), 1);
        std::string why;
        std::unique_ptr<compute::Backend> b = experiments::available_backend(spec, why);
        if (!b) {
          std::printf("  %-36s unavailable: %s\n", spec.c_str(), why.c_str());
          break;
        }
        auto placed_model = std::make_unique<model::LatentVariableModel>(*b, table1_config(100), Y, model::Normalisation{});
        // The default is auto: the model goes to the device auto picks for it (and says why).
        if (is_default)
          if (const auto placed = model::place_on_fastest_device("", b, placed_model); placed.automatic)
            std::printf("  (default: %s)\n", placed.reason.c_str());
        model::LatentVariableModel& m = *placed_model;
        double cpu_ms = 0;
        const double ms = median_eval_ms(m, reps, &cpu_ms);
        if (first_ms == 0) first_ms = ms;
        const std::string label = is_default ? "default: " + b->name() : b->name() + (fused ? " fused" : " unfused");
        std::printf("  %-36s %9.2f %9.2f %7.2f %8.1f\n", label.c_str(), ms, cpu_ms, ms / first_ms, flops / ms / 1e6);
        if (ms < best) {
          best = ms;
          fastest = spec;
        }
      }
      if (user_env) setenv("TCLVM_FITC_TUNING", user_tuning.c_str(), 1);  // the user's settings again
      else unsetenv("TCLVM_FITC_TUNING");
    }
    std::printf("  (wall: median of %d; CPU: process CPU time per evaluation, all threads; ratio: wall / the first "
                "row's; a shared machine: compare ratios within this run)\n",
                reps);
    if (iterations > 0 && !fastest.empty()) {
      const std::string dev = train_device.empty() ? fastest : train_device;
      auto b = compute::make_backend(dev);
      model::LatentVariableModel m(*b, table1_config(100), Y, {});
      const TimedTraining t = timed_train(m, iterations);
      const optimise::Summary& s = t.summary;
      std::printf("  L-BFGS on %s: %ld iterations in %.2f s wall, %.2f s CPU (%.2f ms/iteration); %s, objective %.2f -> %.2f\n",
                  b->name().c_str(), s.iterations, t.wall_s, t.cpu_s,
                  1e3 * t.wall_s / std::max<long>(s.iterations, 1), s.termination.c_str(), s.initial_objective,
                  s.final_objective);
    }
    const std::vector<std::string> scaling_list =
        scaling_devices.empty() ? std::vector<std::string>{fastest} : split(scaling_devices, "--scaling-device");
    for (const std::string& dev : no_scaling || fastest.empty() ? std::vector<std::string>{} : scaling_list) {
      std::printf("scaling (%s, data tiled with N(0, 0.05^2) noise; each run in its own process):\n", dev.c_str());
      for (const auto& [N, M] : scaling) {
        std::fflush(stdout);
        const pid_t pid = fork();
        if (pid == 0) {
          try {
            auto b = compute::make_backend(dev);
            model::LatentVariableModel m(*b, table1_config(M), tile(Y, N, 7), {});
            double cpu_ms = 0;
            const bool huge = N >= 1000000;  // one evaluation, the first: minutes each
            const double ms = median_eval_ms(m, huge ? 1 : N >= 100000 ? 3 : 5, &cpu_ms, !huge);
            std::printf("  N = %7ld  M = %3ld  %9.1f ms per objective+gradient (CPU %9.1f ms)  peak memory %7.1f MiB%s\n",
                        N, M, ms, cpu_ms, peak_rss_mib(), huge ? "  (one evaluation, no warm-up)" : "");
            if (scaling_iterations > 0) {
              std::fflush(stdout);
              const TimedTraining t = timed_train(m, scaling_iterations);
              std::printf("  N = %7ld  M = %3ld  trained %ld L-BFGS iterations (%s: %s) in %.1f s wall, %.1f s CPU; "
                          "peak memory with the optimiser %7.1f MiB\n",
                          N, M, t.summary.iterations, t.summary.termination.c_str(), t.summary.message.c_str(),
                          t.wall_s, t.cpu_s, peak_rss_mib());
            }
          } catch (const std::exception& e) {
            std::printf("  N = %7ld  M = %3ld  failed: %s\n", N, M, e.what());
          }
          std::fflush(stdout);
          _exit(0);
        }
        int st = 0;
        waitpid(pid, &st, 0);
        if (!WIFEXITED(st))  // e.g. killed for memory: say so rather than print nothing
          std::printf("  N = %7ld  M = %3ld  failed: the run ended by signal %d\n", N, M,
                      WIFSIGNALED(st) ? WTERMSIG(st) : 0);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_fitc: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
