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

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts("bench_covariance options");
  std::string backends, ns, ms;
  int q = 3, repeats = 3;
  opts.add_options()("help,h", "this help")
      ("device", po::value(&backends)->default_value("cpu,opencl"), "comma-separated device specs to time: cpu | opencl | opencl:PLATFORM:DEVICE")
      ("n", po::value(&ns)->default_value("2613,20000,100000"), "values of N (rows of X)")
      ("m", po::value(&ms)->default_value("100,500"), "values of M (rows of Z)")
      ("q", po::value(&q)->default_value(3), "input dimension")
      ("repeats", po::value(&repeats)->default_value(3), "timed repetitions per case (the best is reported)");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    if (vm.count("help")) {
      std::cout << opts;
      return 0;
    }
    po::notify(vm);
    if (q < 1) throw std::runtime_error("--q must be >= 1, got " + std::to_string(q));
    if (repeats < 1) throw std::runtime_error("--repeats must be >= 1, got " + std::to_string(repeats));
    const auto Ns = parse_list(ns, "n"), Ms = parse_list(ms, "m");
    std::vector<std::string> specs;
    {
      std::stringstream ss(backends);
      std::string s;
      while (std::getline(ss, s, ',')) specs.push_back(s);
    }

    const double peak = eigen_dgemm_gflops(5);
    std::printf("machine DGEMM rate (Eigen, 1000^3, one thread): %.2f GFLOP/s\n", peak);
    std::printf("%-12s %7s %4s %2s  %-9s %10s %9s %8s\n", "backend", "N", "M", "q", "op", "ms", "GFLOP/s",
                "/DGEMM");
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (const auto& spec : specs) {
      auto b = make_backend(spec);
      std::fprintf(stderr, "# %s\n", b->description().c_str());
      {  // the backend's own square DGEMM, the same product as the machine rate above
        const long s = 1000;
        auto A = b->upload(MatrixXd::Random(s, s)), B = b->upload(MatrixXd::Random(s, s));
        auto C = b->allocate(s, s);
        const double ms = best_ms(*b, repeats, [&] { b->gemm(Transpose::No, Transpose::No, 1, A, B, 0, C); });
        const double gf = 2.0 * s * s * s / (ms * 1e-3) / 1e9;
        std::printf("%-12s %7ld %4ld %2s  %-9s %10.2f %9.2f %8.3f\n", b->name().c_str(), s, s, "-", "gemm_nn",
                    ms, gf, gf / peak);
      }
      for (long N : Ns)
        for (long M : Ms) {
          MatrixXd X(N, q), Z(M, q), G(N, M);
          for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = u(rng);
          for (Eigen::Index i = 0; i < Z.size(); ++i) Z.data()[i] = u(rng);
          for (Eigen::Index i = 0; i < G.size(); ++i) G.data()[i] = u(rng);
          const Eigen::VectorXd w = Eigen::VectorXd::Constant(q, 2.0);
          auto Xd = b->upload(X), Zd = b->upload(Z), Gd = b->upload(G);
          G.resize(0, 0);
          auto Kd = b->allocate(N, M), C = b->allocate(N, M), CM = b->allocate(M, M);
          auto dX = b->allocate(N, q), dZ = b->allocate(M, q);
          Eigen::VectorXd dw = Eigen::VectorXd::Zero(q);
          double dv = 0;
          const double nm = double(N) * M;
          struct Row {
            const char* op;
            double ms, flops;
          } rows[] = {
              {"cross", best_ms(*b, repeats, [&] { b->sqexp_cross(Xd, Zd, w, 1.3, Kd); }), nm * (3 * q + 3)},
              {"contract",
               best_ms(*b, repeats, [&] { b->sqexp_contract(Xd, Zd, w, 1.3, Gd, &dX, &dZ, &dw, &dv); }),
               nm * (8 * q + 4)},
              {"gemm_nt", best_ms(*b, repeats, [&] { b->gemm(Transpose::No, Transpose::Yes, 1, Xd, Zd, 0, C); }),
               2 * nm * q},
              {"gemm_tn", best_ms(*b, repeats, [&] { b->gemm(Transpose::Yes, Transpose::No, 1, Kd, Kd, 0, CM); }),
               2.0 * M * M * N},
          };
          for (const auto& r : rows) {
            const double gf = r.flops / (r.ms * 1e-3) / 1e9;
            std::printf("%-12s %7ld %4ld %2d  %-9s %10.2f %9.2f %8.3f\n", b->name().c_str(), N, M, q, r.op, r.ms, gf,
                        gf / peak);
            std::fflush(stdout);
          }
        }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_covariance: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
