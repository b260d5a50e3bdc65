// GPmat's FITC and full-GP log likelihoods and gradients (gpFitc.json, gpFtc.json; see
// ../shared/data/oracles/README.md for the conventions and the tolerances used here).
#include <catch2/catch.hpp>

#include "likelihood/fitc_likelihood.h"
#include "likelihood/full_gp_likelihood.h"
#include "likelihood_helpers.h"
#include "support/backends.h"
#include "support/json.h"
#include "support/paths.h"

using namespace tclvm;
using namespace tclvm::test;

namespace {
std::unique_ptr<covariance::Covariance> gpmat_kernel(const Json& h) {
  covariance::Rbf r(2, h.at("rbf.inverseWidth").number(), h.at("rbf.variance").number());
  covariance::Linear l(2, h.at("lin.variance").number());
  covariance::Bias bi(2, h.at("bias.variance").number());
  covariance::White w(2, h.at("white.variance").number());
  return covariance::make_sum({&r, &l, &bi, &w});
}
Eigen::VectorXd gpmat_log_grads(const Json& g) {
  Eigen::VectorXd v(5);
  v << g.at("rbf.inverseWidth").number(), g.at("rbf.variance").number(),
      g.at("lin.variance").number(), g.at("bias.variance").number(),
      g.at("white.variance").number();
  return v;
}
double normwise(const Eigen::MatrixXd& mine, const Eigen::MatrixXd& oracle) {
  return (mine - oracle).cwiseAbs().maxCoeff() / oracle.cwiseAbs().maxCoeff();
}
}  // namespace

TEST_CASE("FITC reproduces GPmat's gpFitc oracle", "[likelihood][oracle][fitc]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Json j = Json::parse_file(data / "oracles" / "gpFitc.json");
  const Eigen::MatrixXd X = j.at("X").matrix(), Xu = j.at("X_u").matrix();
  Eigen::MatrixXd y = j.at("y").vector();
  y.array() -= j.at("bias").number();
  auto k = gpmat_kernel(j.at("hyperparameters"));
  // The oracle's log beta is the stored optimiser value (its last parameter).
  const Eigen::VectorXd pv = j.at("parameter_vector").at("values").vector();
  const double log_beta = pv[pv.size() - 1];
  for (compute::Backend* b : test_backends()) {
    INFO("backend " << b->name());
    likelihood::FitcLikelihood lik(*b, y);
    LikelihoodProblem p{b, &lik, k.get(), 500, 50, 2, true};
    Eigen::VectorXd g;
    // Our objective is -log p; the oracle is log p.
    const double v = p(p.pack(X, Xu, log_beta), &g);
    const double ll = j.at("log_likelihood").at("value").number();
    // 1e-11: FITC multiplies by explicit M x M inverses of the Cholesky factors (gemm
    // instead of triangular solves, for speed), which costs about 1e-12 relative here.
    CHECK(std::abs(-v - ll) <= 1e-11 * std::abs(ll));
    CHECK(lik.jitter() == 0);
    const Eigen::MatrixXd dXu = -Eigen::Map<const Eigen::MatrixXd>(g.data() + 1000, 50, 2);
    const Eigen::MatrixXd oracle_dXu = j.at("gradients").at("dll_dX_u").at("value").matrix();
    CHECK(normwise(dXu, oracle_dXu) <= 1e-8);
    const Eigen::VectorXd dlog = -g.segment(1100, 5);
    const Eigen::VectorXd oracle_dlog = gpmat_log_grads(j.at("gradients").at("dll_dlog_hyper"));
    CHECK(normwise(dlog, oracle_dlog) <= 1e-10);
    const double dbeta = -g[1105];
    const double oracle_dbeta = j.at("gradients").at("dll_dlog_hyper").at("beta").number();
    CHECK(std::abs(dbeta - oracle_dbeta) <= 1e-8 * std::abs(oracle_dbeta));
  }
}

TEST_CASE("the exact GP reproduces GPmat's gpFtc oracle", "[likelihood][oracle][full]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  const Json j = Json::parse_file(data / "oracles" / "gpFtc.json");
  const Eigen::MatrixXd X = j.at("X").matrix();
  Eigen::MatrixXd y = j.at("y").vector();
  y.array() -= j.at("bias").number();
  auto k = gpmat_kernel(j.at("hyperparameters"));
  for (compute::Backend* b : test_backends()) {
    INFO("backend " << b->name());
    likelihood::FullGpLikelihood lik(*b, y, /*has_beta=*/false);
    LikelihoodProblem p{b, &lik, k.get(), 500, 0, 2, false};
    Eigen::VectorXd g;
    const double v = p(p.pack(X, {}, 0.0), &g);
    // This GPmat version omits -(N/2) log 2 pi.
    const double ll = j.at("log_likelihood").at("value").number() - 250.0 * std::log(2 * M_PI);
    CHECK(std::abs(-v - ll) <= 1e-12 * std::abs(ll));
    const Eigen::VectorXd dlog = -g.segment(1000, 5);
    const Eigen::VectorXd oracle = gpmat_log_grads(j.at("gradients").at("dll_dlog_hyper"));
    CHECK(normwise(dlog, oracle) <= 1e-12);
    CHECK(g[1005] == 0.0);
  }
}
