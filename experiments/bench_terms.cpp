// bench_terms: where the time of one objective + gradient goes in the full Table 1 model
// (FITC mapping M = 100 tied, MLP back-constraint H = 10, FITC GPDM per activity on
// differences, q = 3) on the CMU-35 training set: the median time of the whole evaluation
// and of each part (the back-constraint's map and chain rule, each objective term), timed
// in rounds (whole, then each part) so that what the whole spends beyond its parts is
// measured within one round; what one evaluation moves between host and device (the
// backend's counts); on each backend asked for; and the wall time of a training run.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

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
double time_ms(F&& f) {
  const auto a = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
}
double median(std::vector<double> t) {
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
      "repeats", po::value(&repeats)->default_value(repeats), "rounds (one whole evaluation and each part once) per median")(
      "iterations", po::value(&iterations)->default_value(iterations), "training iterations to time (0: none)")(
      "latent-dim,q", po::value(&q)->default_value(q), "q")("inducing,M", po::value(&M)->default_value(M), "M in both GPs");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, opts), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  if (repeats < 1) throw Error("--repeats must be at least 1, not " + std::to_string(repeats));
  const data::Sequences seqs = data::load_training_set(data).data.concatenate();
  const auto norm = data::Normalisation::fit(seqs.Y);
  const std::vector<Eigen::Index> lengths = seqs.lengths();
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
    // What one whole evaluation moves and makes (the backend's counting hook).
    b->reset_counts();
    m->objective(theta, &g);
    const compute::BackendCounts n = b->counts();
    // Rounds: the whole evaluation, then each part once, in the model's order; so that a
    // change of the shared machine's load between them hits the whole and its parts alike,
    // and "whole - parts" is a difference within one round, not between two timing loops.
    Eigen::MatrixXd X = m->X(), dX = Eigen::MatrixXd::Zero(X.rows(), X.cols());
    Eigen::VectorXd dA(m->back_constraints().num_params());
    const auto& terms = m->terms();
    std::vector<Eigen::VectorXd> dp;
    for (const auto& t : terms) dp.emplace_back(t->num_params());
    std::vector<std::vector<double>> part_ms(terms.size() + 1);
    std::vector<double> whole_ms, gap_ms;
    for (int r = 0; r < repeats; ++r) {
      whole_ms.push_back(time_ms([&] { m->objective(theta, &g); }));
      double parts = 0;
      part_ms[0].push_back(time_ms([&] {
        m->back_constraints().map(X);
        dA.setZero();
        m->back_constraints().gradient(dX, dA);
      }));
      parts += part_ms[0].back();
      for (std::size_t i = 0; i < terms.size(); ++i) {
        part_ms[i + 1].push_back(time_ms([&] {
          dX.setZero();
          terms[i]->evaluate(m->X(), &dX, dp[i]);
        }));
        parts += part_ms[i + 1].back();
      }
      gap_ms.push_back(whole_ms.back() - parts);
    }
    const double total = median(whole_ms);
    std::printf("\n%s: one objective + gradient %.2f ms (median of %d)\n", b->name().c_str(), total, repeats);
    std::printf("  per evaluation: %ld uploads (%ld B), %ld downloads (%ld B), %ld buffers made, %ld launches\n",
                n.uploads, n.bytes_up, n.downloads, n.bytes_down, n.allocations, n.launches);
    std::printf("  %-22s %9s %7s\n", "part", "ms", "share");
    for (std::size_t i = 0; i <= terms.size(); ++i) {
      const double ms = median(part_ms[i]);
      std::printf("  %-22s %9.2f %6.1f%%\n", i == 0 ? "back-constraint (mlp)" : terms[i - 1]->name().c_str(), ms,
                  100 * ms / total);
    }
    std::printf("  %-22s %9.2f %6.1f%%  (whole - sum of the parts, median over rounds)\n", "rest", median(gap_ms),
                100 * median(gap_ms) / total);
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
