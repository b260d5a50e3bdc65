// The per-frame reconstruction in a small latent space (a trained model's latents can
// spread over 0.03 with a kernel length scale of 0.01): the optimiser must still move the
// point from its starting candidate to the optimum (it once stopped at the start when
// L-BFGS's first steepest-descent step, of length |grad| ~ 1e5, left the data).
#include <catch2/catch.hpp>

#include <cmath>

#include "covariance/rbf.h"
#include "infer/predictive.h"
#include "infer/reconstruct.h"

using namespace tclvm;

TEST_CASE("reconstruct_points moves a frame from its candidate in a small latent space", "[missing_data][reconstruct]") {
  const double width = 0.01;  // length scale
  const Eigen::Index M = 25, D = 6;
  const covariance::Rbf kernel(1, 1.0 / (width * width), 1.0);
  Eigen::MatrixXd U(M, 1);
  for (Eigen::Index i = 0; i < M; ++i) U(i, 0) = 0.06 * i / (M - 1);  // spacing 0.0025
  // Outputs: smooth functions of x on the length scale, interpolated exactly at U.
  const auto f = [&](double x, Eigen::Index d) { return std::sin(x / (2 * width) + d); };
  Eigen::MatrixXd Yu(M, D), Kuu(M, M);
  for (Eigen::Index i = 0; i < M; ++i) {
    for (Eigen::Index d = 0; d < D; ++d) Yu(i, d) = f(U(i, 0), d);
    for (Eigen::Index j = 0; j < M; ++j) Kuu(i, j) = std::exp(-0.5 * std::pow((U(i, 0) - U(j, 0)) / width, 2));
  }
  Kuu.diagonal().array() += 1e-6;
  const Eigen::MatrixXd Kinv = Kuu.ldlt().solve(Eigen::MatrixXd::Identity(M, M));
  infer::Predictive mapping(kernel, {U, Kinv * Yu, Kinv});
  // One frame between two candidates, its last two columns missing.
  const double x_true = 0.0312;
  Eigen::MatrixXd y(1, D);
  for (Eigen::Index d = 0; d < D; ++d) y(0, d) = f(x_true, d);
  const infer::Observed obs = infer::Observed::missing_columns(1, D, {4, 5}, 0);
  infer::ReconstructionOptions o;
  o.noise_variance = 1e-4;
  o.latent_prior_variance = 1.0;
  const infer::Reconstruction r = infer::reconstruct_points(mapping, y.cwiseProduct(obs.mask.cast<double>()), obs, U, o);
  INFO("x " << r.X(0, 0) << " (true " << x_true << ")");
  // The nearest candidates are 0.0300 and 0.0325: the optimum lies between them.
  CHECK(std::abs(r.X(0, 0) - x_true) < 2e-4);
  CHECK(r.Y(0, 4) == Approx(f(x_true, 4)).margin(2e-2));
  CHECK(r.Y(0, 5) == Approx(f(x_true, 5)).margin(2e-2));
}
