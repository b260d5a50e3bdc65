// bench_covariance: times the squared-exponential covariance block K(X, Z), its gradient
// contraction (dX, dZ, dw, dvariance from G = dL/dK) and GEMMs of the same shape, on every
// requested backend in one run, against the machine's own DGEMM rate (Eigen, 1000^3, one
// thread, measured in the same run: the practical limit).
//
// Flop counts are nominal (an exp counts as one flop):
//   cross     N M (3q + 3)
//   contract  N M (3q + 3 + 1 + 5q)   (K recomputed, t = G K, per-d diff, dX, dZ, dw terms)
//   gemm_nt   2 N M q                 (C = X Z^T: the N x M output of the cross block)
//   gemm_tn   2 M M N                 (C = K^T K: FITC's K_uf K_fu, the flop-heavy product)
//   gemm_nn   2 s^3, s = 1000          (the backend's square DGEMM, once per backend)
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>

#include "compute/make_backend.h"

namespace po = boost::program_options;
using namespace tclvm::compute;
using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;

namespace {

std::vector<long> parse_list(const std::string& s, const char* flag) {
  std::vector<long> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      long x = std::stol(item, &used);
      if (used != item.size() || x < 1) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw std::runtime_error(std::string("--") + flag + ": expected a comma-separated list of positive integers, got '" + s + "'");
    }
  }
  return v;
}

template <class F>
double best_ms(Backend& b, int repeats, F&& f) {
  f();  // warm-up: kernel compilation, CLBlast's program cache, first-touch pages
  b.finish();
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    b.finish();
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return best;
}

double eigen_dgemm_gflops(int repeats) {
  const int n = 1000;
  MatrixXd A = MatrixXd::Random(n, n), B = MatrixXd::Random(n, n), C(n, n);
  C.noalias() = A * B;
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    C.noalias() = A * B;
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  if (C(0, 0) == 12345.678) std::puts("");  // keep the product alive
  return 2.0 * n * n * n / best / 1e9;
}

// The flags, checked: the device specs as given, N and M as positive-integer lists.
struct Flags {
  std::vector<std::string> devices;
  std::vector<long> Ns, Ms;
  int q = 3, repeats = 3;
};

// The flags, or nothing after --help (printed). Throws on a bad flag or value, naming it.
std::optional<Flags> parse_flags(int argc, char** argv) {
  po::options_description opts("bench_covariance options");
  std::string backends, ns, ms;
  Flags f;
  opts.add_options()("help,h", "this help")
      ("device", po::value(&backends)->default_value("cpu,opencl"), "comma-separated device specs to time: cpu | opencl | opencl:PLATFORM:DEVICE")
      ("n", po::value(&ns)->default_value("2613,20000,100000"), "values of N (rows of X)")
      ("m", po::value(&ms)->default_value("100,500"), "values of M (rows of Z)")
      ("q", po::value(&f.q)->default_value(3), "input dimension")
      ("repeats", po::value(&f.repeats)->default_value(3), "timed repetitions per case (the best is reported)");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, opts), vm);
  if (vm.count("help")) {
    std::cout << opts;
    return std::nullopt;
  }
  po::notify(vm);
  if (f.q < 1) throw std::runtime_error("--q must be >= 1, got " + std::to_string(f.q));
  if (f.repeats < 1) throw std::runtime_error("--repeats must be >= 1, got " + std::to_string(f.repeats));
  f.Ns = parse_list(ns, "n");
  f.Ms = parse_list(ms, "m");
  std::stringstream ss(backends);
  for (std::string s; std::getline(ss, s, ',');) f.devices.push_back(s);
  return f;
}

// One line of the table; q is "-" for the square DGEMM, which has none.
void print_row(const Backend& b, long N, long M, const std::string& q, const char* op, double ms, double flops,
               double peak) {
  const double gf = flops / (ms * 1e-3) / 1e9;
  std::printf("%-12s %7ld %4ld %2s  %-9s %10.2f %9.2f %8.3f\n", b.name().c_str(), N, M, q.c_str(), op, ms, gf,
              gf / peak);
  std::fflush(stdout);
}

// The backend's own square DGEMM, the same product as the machine rate it is held against.
void time_square_gemm(Backend& b, int repeats, double peak) {
  const long s = 1000;
  auto A = b.upload(MatrixXd::Random(s, s)), B = b.upload(MatrixXd::Random(s, s));
  auto C = b.allocate(s, s);
  const double ms = best_ms(b, repeats, [&] { b.gemm(Transpose::No, Transpose::No, 1, A, B, 0, C); });
  print_row(b, s, s, "-", "gemm_nn", ms, 2.0 * s * s * s, peak);
}

// Uniform(-1, 1) entries from one stream for every case, so that a run's inputs depend only
// on the flags.
struct Inputs {
  std::mt19937 rng{7};
  std::uniform_real_distribution<double> u{-1, 1};
  MatrixXd draw(long rows, long cols) {
    MatrixXd A(rows, cols);
    for (Eigen::Index i = 0; i < A.size(); ++i) A.data()[i] = u(rng);
    return A;
  }
};

// The four operations at one (N, M): the cross block, its contraction and the two GEMMs of
// the same shape, with the nominal flop counts of the header.
void time_case(Backend& b, long N, long M, int q, int repeats, double peak, Inputs& in) {
  const MatrixXd X = in.draw(N, q), Z = in.draw(M, q);
  auto Xd = b.upload(X), Zd = b.upload(Z), Gd = b.upload(in.draw(N, M));  // G not kept on the host
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(q, 2.0);
  auto Kd = b.allocate(N, M), C = b.allocate(N, M), CM = b.allocate(M, M);
  auto dX = b.allocate(N, q), dZ = b.allocate(M, q);
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(q);
  double dv = 0;
  const double nm = double(N) * M;
  struct Row {
    const char* op;
    double ms, flops;
  } rows[] = {
      {"cross", best_ms(b, repeats, [&] { b.sqexp_cross(Xd, Zd, w, 1.3, Kd); }), nm * (3 * q + 3)},
      {"contract", best_ms(b, repeats, [&] { b.sqexp_contract(Xd, Zd, w, 1.3, Gd, &dX, &dZ, &dw, &dv); }),
       nm * (8 * q + 4)},
      {"gemm_nt", best_ms(b, repeats, [&] { b.gemm(Transpose::No, Transpose::Yes, 1, Xd, Zd, 0, C); }), 2 * nm * q},
      {"gemm_tn", best_ms(b, repeats, [&] { b.gemm(Transpose::Yes, Transpose::No, 1, Kd, Kd, 0, CM); }),
       2.0 * M * M * N},
  };
  for (const auto& r : rows) print_row(b, N, M, std::to_string(q), r.op, r.ms, r.flops, peak);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::optional<Flags> f = parse_flags(argc, argv);
    if (!f) return 0;
    const double peak = eigen_dgemm_gflops(5);
    std::printf("machine DGEMM rate (Eigen, 1000^3, one thread): %.2f GFLOP/s\n", peak);
    std::printf("%-12s %7s %4s %2s  %-9s %10s %9s %8s\n", "backend", "N", "M", "q", "op", "ms", "GFLOP/s",
                "/DGEMM");
    Inputs inputs;
    for (const auto& spec : f->devices) {
      auto b = make_backend(spec);
      std::fprintf(stderr, "# %s\n", b->description().c_str());
      time_square_gemm(*b, f->repeats, peak);
      for (long N : f->Ns)
        for (long M : f->Ms) time_case(*b, N, M, f->q, f->repeats, peak, inputs);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_covariance: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
