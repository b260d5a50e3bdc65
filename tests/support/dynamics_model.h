#pragma once
// A small GP-LVM with a GPDM prior for tests: a loop in D = 4 (two turns over N frames) as
// two sequences of N/2, a walk and a run, on the CPU backend unless another is given.
// Header-only (see backends.h).
#include <cmath>
#include <memory>

#include "model/latent_variable_model.h"
#include "priors/gpdm_prior.h"
#include "support/backends.h"

namespace tclvm::test {

inline std::unique_ptr<model::LatentVariableModel> loop_model_with_dynamics(Eigen::Index N, Eigen::Index inducing,
                                                                            const model::DynamicsConfig& dc,
                                                                            compute::Backend& backend = cpu_backend()) {
  Eigen::MatrixXd Y(N, 4);
  for (Eigen::Index i = 0; i < N; ++i) {
    const double t = 4 * M_PI * static_cast<double>(i) / static_cast<double>(N);
    Y.row(i) << std::cos(t), std::sin(t), 0.5 * std::cos(2 * t), 0.2 * std::sin(3 * t);
  }
  Y.rowwise() -= Y.colwise().mean();
  model::ModelConfig c;
  c.latent_dim = 2;
  c.inducing = inducing;
  c.mapping.beta = 50;
  auto m = std::make_unique<model::LatentVariableModel>(backend, c, Y, model::Normalisation{});
  m->add_term(std::make_unique<model::GpdmPrior>(backend, dc,
                                                 model::make_sequences({N / 2, N - N / 2}, {"walk", "run"}), m->X()));
  return m;
}

}  // namespace tclvm::test
