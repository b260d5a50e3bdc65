// FITC and exact GP likelihoods: gradients of every parameter group against finite
// differences, FITC with Z = X equal to the exact GP, and both backends agreeing.
#include <catch2/catch.hpp>

#include "likelihood/jitter_cholesky.h"

#include "likelihood/fitc_likelihood.h"
#include "likelihood/full_gp_likelihood.h"
#include "likelihood_helpers.h"
#include "support/backends.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::test;

TEST_CASE("FITC gradients match finite differences for X, Z, kernel and beta", "[likelihood][fitc][gradient]") {
  std::vector<compute::Backend*> backends = test_backends();  // their FITC row passes
  backends.push_back(&unfused_cpu_backend());                 // and the unfused stages
  for (compute::Backend* b : backends) {
    INFO("backend " << b->name() << (b == &unfused_cpu_backend() ? " (unfused)" : ""));
    Eigen::MatrixXd X, Y;
    make_data(40, 2, 3, 7, X, Y);
    const Eigen::MatrixXd Z = X.topRows(8) + 0.1 * Eigen::MatrixXd::Random(8, 2);
    auto k = rbf_bias_white(2, 1.5, 0.8, 0.2, 0.05);
    likelihood::FitcLikelihood lik(*b, Y);
    LikelihoodProblem p{b, &lik, k.get(), 40, 8, 2, true};
    const Eigen::VectorXd t = p.pack(X, Z, std::log(20.0));
    GradientCheckOptions o;
    o.relative_tolerance = 1e-5;
    const auto r = check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return p(th, g); }, t, o);
    INFO(r.report());
    CHECK(r.ok);
  }
}

TEST_CASE("exact GP gradients match finite differences for X, kernel and beta", "[likelihood][full][gradient]") {
  for (compute::Backend* b : test_backends()) {
    INFO("backend " << b->name());
    Eigen::MatrixXd X, Y;
    make_data(30, 3, 4, 11, X, Y);
    auto k = rbf_bias_white(3, 0.7, 1.2, 0.3, 0.02);
    likelihood::FullGpLikelihood lik(*b, Y);
    LikelihoodProblem p{b, &lik, k.get(), 30, 0, 3, false};
    const auto r = check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return p(th, g); },
                                  p.pack(X, {}, std::log(50.0)));
    INFO(r.report());
    CHECK(r.ok);
  }
}

TEST_CASE("FITC with Z = X equals the exact GP", "[likelihood][fitc]") {
  compute::Backend& b = cpu_backend();
  Eigen::MatrixXd X, Y;
  make_data(25, 2, 3, 3, X, Y);
  // White noise sits in K_uu and diag K_ff, not in K_uf (GPmat): with it, Q_ff != K_ff
  // off the diagonal. The identity holds for the noise-free part, so use no white here and
  // let beta carry the noise.
  covariance::Rbf r(2, 2.0, 1.0);
  covariance::Bias bi(2, 0.1);
  auto k = covariance::make_sum({&r, &bi});
  likelihood::FitcLikelihood fitc(b, Y);
  likelihood::FullGpLikelihood full(b, Y);
  fitc.set_jitter(0);
  LikelihoodProblem pf{&b, &fitc, k.get(), 25, 25, 2, true};
  LikelihoodProblem pe{&b, &full, k.get(), 25, 0, 2, false};
  const double lb = std::log(100.0);
  Eigen::VectorXd gf, ge;
  const double vf = pf(pf.pack(X, X, lb), &gf);
  const double ve = pe(pe.pack(X, {}, lb), &ge);
  CHECK(std::abs(vf - ve) <= 1e-8 * std::abs(ve));
  // The kernel and beta gradients agree too (X and Z together in FITC make up dX).
  const Eigen::Index nx = 25 * 2, nk = k->num_params();
  Eigen::VectorXd dx_fitc = gf.head(nx) + gf.segment(nx, nx);
  CHECK((dx_fitc - ge.head(nx)).norm() <= 1e-6 * ge.head(nx).norm());
  CHECK((gf.tail(nk + 1) - ge.tail(nk + 1)).norm() <= 1e-6 * ge.tail(nk + 1).norm());
}

TEST_CASE("OpenCL and CPU likelihoods agree to 1e-9", "[likelihood][opencl]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(cl);
  Eigen::MatrixXd X, Y;
  make_data(300, 3, 7, 5, X, Y);
  const Eigen::MatrixXd Z = X.topRows(37);
  auto k = rbf_bias_white(3, 1.3, 0.9, 0.1, 0.01);
  for (int approx = 0; approx < 2; ++approx) {
    std::unique_ptr<likelihood::Likelihood> lc, lo;
    if (approx == 0) {
      lc = std::make_unique<likelihood::FitcLikelihood>(cpu_backend(), Y);
      lo = std::make_unique<likelihood::FitcLikelihood>(*cl, Y);
    } else {
      lc = std::make_unique<likelihood::FullGpLikelihood>(cpu_backend(), Y);
      lo = std::make_unique<likelihood::FullGpLikelihood>(*cl, Y);
    }
    const bool z = approx == 0;
    LikelihoodProblem pc{&cpu_backend(), lc.get(), k.get(), 300, 37, 3, z};
    LikelihoodProblem po{cl, lo.get(), k.get(), 300, 37, 3, z};
    Eigen::VectorXd gc, go;
    const Eigen::VectorXd t = pc.pack(X, Z, std::log(30.0));
    const double vc = pc(t, &gc), vo = po(t, &go);
    INFO(lc->name());
    CHECK(std::abs(vc - vo) <= 1e-9 * std::abs(vc));
    CHECK((gc - go).cwiseAbs().maxCoeff() <= 1e-9 * gc.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("jitter never grows past kMaxJitter, what a model file may record", "[likelihood][jitter]") {
  // A diverged variance (1e16 on the diagonal) used to take a jitter of 1e14, and training
  // wrote a model file its own loader refused (a jitter in [0, 1e6]).
  Eigen::MatrixXd K = Eigen::MatrixXd::Constant(3, 3, 1e16);
  K(0, 1) = K(1, 0) = 2e16;  // not positive definite at any jitter <= 1e6
  double jitter = 0;
  Eigen::MatrixXd L;
  CHECK_THROWS_AS(likelihood::jitter_cholesky(K, jitter, L, "K_big"), NumericalError);
  CHECK_THROWS_WITH(likelihood::jitter_cholesky(K, jitter, L, "K_big"), Catch::Matchers::Contains("K_big") && Catch::Matchers::Contains("jitter 1e+06"));
  // A matrix that a jitter up to the cap mends still gets it.
  Eigen::MatrixXd S = Eigen::MatrixXd::Constant(2, 2, 1e8);  // singular, mean diagonal 1e8
  jitter = 0;
  CHECK(likelihood::jitter_cholesky(S, jitter, L, "S"));
  CHECK(jitter > 0);
  CHECK(jitter <= likelihood::kMaxJitter);
}

TEST_CASE("a singular K_uu gets jitter, recorded, broken input is a NumericalError", "[likelihood][jitter]") {
  compute::Backend& b = cpu_backend();
  Eigen::MatrixXd X, Y;
  make_data(20, 2, 2, 9, X, Y);
  covariance::Rbf r(2, 1.0, 1.0);
  auto k = r.clone();
  likelihood::FitcLikelihood lik(b, Y);
  // Two identical inducing points and no white: K_uu is exactly singular.
  Eigen::MatrixXd Z = X.topRows(5);
  Z.row(1) = Z.row(0);
  LikelihoodProblem p{&b, &lik, k.get(), 20, 5, 2, true};
  Eigen::VectorXd g;
  const double v = p(p.pack(X, Z, std::log(10.0)), &g);
  CHECK(std::isfinite(v));
  CHECK(lik.jitter() > 0);
  CHECK(lik.jitter_grew());
  Eigen::MatrixXd Xbad = X;
  Xbad(3, 1) = std::nan("");
  CHECK_THROWS_AS(p(p.pack(Xbad, Z, std::log(10.0)), &g), Error);
}
