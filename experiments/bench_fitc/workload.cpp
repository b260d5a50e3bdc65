#include "bench_fitc/workload.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "data/cmu35.h"
#include "data/data_source.h"
#include "data/normalisation.h"

namespace tclvm::bench_fitc {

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

}  // namespace

Workload load_workload(const std::optional<std::string>& data) {
  Workload w;
  if (auto dir = data::resolve_cmu35_dir(data)) {
    const Eigen::MatrixXd raw = data::load_cmu35(*dir, data::cmu35_training_trials()).concatenate().Y;
    w.Y = data::Normalisation::fit(raw).apply(raw);
    w.source = "CMU-35 training set";
  } else {
    w.Y = data::Normalisation::fit(generated(2613, 59, 1)).apply(generated(2613, 59, 1));
    w.source = "generated stand-in";
  }
  std::printf("workload: %s, N = %ld, D = %ld, q = 3, M = 100 tied, FITC, rbf+bias+white\n", w.source.c_str(),
              static_cast<long>(w.Y.rows()), static_cast<long>(w.Y.cols()));
  return w;
}

model::ModelConfig table1_config(long M) {
  model::ModelConfig c;
  c.latent_dim = 3;
  c.inducing = M;
  c.mapping.approx = model::Approximation::Fitc;
  return c;
}

Eigen::MatrixXd tile(const Eigen::MatrixXd& Y, long N, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 0.05);
  Eigen::MatrixXd T(N, Y.cols());
  for (long i = 0; i < N; ++i)
    for (long d = 0; d < Y.cols(); ++d) T(i, d) = Y(i % Y.rows(), d) + n(rng);
  return T;
}

}  // namespace tclvm::bench_fitc
