// bench_terms: where the time of one objective + gradient goes in the full Table 1 model
// (FITC mapping M = 100 tied, MLP back-constraint H = 10, FITC GPDM per activity on
// differences, q = 3) on the CMU-35 training set: the median time of the whole evaluation
// and of each part (the back-constraint's map and chain rule, each objective term), on
// each backend asked for, and the wall time of a training run.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "common/backends.h"
#include "data/training_set.h"
#include "data/normalisation.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "util/error.h"

namespace po = boost::program_options;
using namespace tclvm;
using Clock = std::chrono::steady_clock;

namespace {
template <class F>
double median_ms(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) try {
  std::string data, backends = "cpu,opencl";
  int repeats = 30;
  long iterations = 1000, q = 3, M = 100;
  po::options_description opts("bench_terms: time per term of the Table 1 model");
  opts.add_options()("help,h", "this help")("data", po::value(&data), "CMU-35 folder (default: $TCLVM_DATA, else the generated gait)")(
      "device", po::value(&backends)->default_value(backends), "comma-separated device specs to time: cpu | opencl | opencl:PLATFORM:DEVICE")(
      "repeats", po::value(&repeats)->default_value(repeats), "evaluations per median")(
      "iterations", po::value(&iterations)->default_value(iterations), "training iterations to time (0: none)")(
      "latent-dim,q", po::value(&q)->default_value(q), "q")("inducing,M", po::value(&M)->default_value(M), "M in both GPs");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, opts), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  const data::Sequences seqs = data::load_training_set(data).data.concatenate();
  const auto norm = data::Normalisation::fit(seqs.Y);
  std::vector<Eigen::Index> lengths;
  for (int i = 0; i < seqs.sequence_count(); ++i) lengths.push_back(seqs.length(i));
  const auto sequences = model::make_sequences(lengths, seqs.activities);
  std::printf("data: %ld x %ld, %d sequences; model: published Table 1 configuration, q = %ld, M = %ld\n",
              static_cast<long>(seqs.Y.rows()), static_cast<long>(seqs.Y.cols()), seqs.sequence_count(),
              q, M);
  std::size_t at = 0;
  while (at <= backends.size()) {
    const std::size_t comma = backends.find(',', at);
    const std::string spec = backends.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    at = comma == std::string::npos ? backends.size() + 1 : comma + 1;
    std::string why;
    const std::unique_ptr<compute::Backend> b = experiments::available_backend(spec, why);
    if (!b) {
      std::printf("%s: skipped (%s)\n", spec.c_str(), why.c_str());
      continue;
    }
    auto m = model::build_model(*b, model::ModelSpec::published_table1(q, M), norm.apply(seqs.Y),
                                model::Normalisation{norm.bias.transpose(), norm.scale.transpose()}, sequences);
    const Eigen::VectorXd theta = m->params();
    Eigen::VectorXd g;
    m->objective(theta, &g);  // warm-up (and PoCL's compile)
    const double total = median_ms(repeats, [&] { m->objective(theta, &g); });
    std::printf("\n%s: one objective + gradient %.2f ms (median of %d)\n", b->name().c_str(), total, repeats);
    std::printf("  %-22s %9s %7s\n", "part", "ms", "share");
    Eigen::MatrixXd X = m->X(), dX = Eigen::MatrixXd::Zero(X.rows(), X.cols());
    Eigen::VectorXd dA(m->back_constraints().num_params());
    const double bc = median_ms(repeats, [&] {
      m->back_constraints().map(X);
      dA.setZero();
      m->back_constraints().gradient(dX, dA);
    });
    std::printf("  %-22s %9.2f %6.1f%%\n", "back-constraint (mlp)", bc, 100 * bc / total);
    for (const auto& t : m->terms()) {
      Eigen::VectorXd dp(t->num_params());
      const double ms = median_ms(repeats, [&] {
        dX.setZero();
        t->evaluate(m->X(), &dX, dp);
      });
      std::printf("  %-22s %9.2f %6.1f%%\n", t->name().c_str(), ms, 100 * ms / total);
    }
    if (iterations > 0) {
      optimise::TrainOptions o;
      o.lbfgs.max_iterations = iterations;
      o.lbfgs.segment_length = 100;
      const auto s = optimise::train(*m, o);
      std::printf("  training: %ld iterations in %.1f s (%.2f ms per iteration), objective %.1f -> %.1f\n",
                  s.iterations, s.seconds, 1e3 * s.seconds / std::max(1L, s.iterations), s.initial_objective,
                  s.final_objective);
    }
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "bench_terms: error: %s\n", e.what());
  return 1;
}
