// The covariances reproduce GPmat's values (GPc's test .mat files, see
// ../shared/data/oracles/README.md): K blocks, diagonal, parameter gradients for both
// covGrad cases, the per-pair input gradients and the diagonal's input gradient.
#include <catch2/catch.hpp>

#include "covariance/bias.h"
#include "covariance/linear.h"
#include "covariance/rbf.h"
#include "covariance/rbf_ard.h"
#include "covariance/white.h"
#include "support/backends.h"
#include "support/json.h"
#include "support/paths.h"

using namespace tclvm::covariance;
using tclvm::test::Json;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// max|a - b| / max|b|, GPmat's README calls it "normwise"; 0/0 counts as agreement.
double normwise(const MatrixXd& a, const MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  const double scale = b.cwiseAbs().maxCoeff();
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return scale == 0 ? diff : diff / scale;
}

std::unique_ptr<Covariance> from_oracle(const Json& j) {
  const std::string type = j.at("kernel_type").string();
  const Json& h = j.at("hyperparameters");
  if (type == "rbf") return std::make_unique<Rbf>(4, h.at("inverseWidth").number(), h.at("variance").number());
  if (type == "rbfard") {
    VectorXd s(4);
    for (int d = 0; d < 4; ++d) s[d] = h.at("inputScales[" + std::to_string(d) + "]").number();
    return std::make_unique<RbfArd>(4, h.at("inverseWidth").number(), h.at("variance").number(), s);
  }
  if (type == "white") return std::make_unique<White>(4, h.at("variance").number());
  if (type == "bias") return std::make_unique<Bias>(4, h.at("variance").number());
  if (type == "lin") return std::make_unique<Linear>(4, h.at("variance").number());
  FAIL("unknown kernel_type " << type);
  return nullptr;
}

// Natural-unit hyperparameters in GPmat's order, matching our log-space parameter order.
VectorXd natural(const Covariance& c) { return c.params().array().exp(); }

void check_oracle(tclvm::compute::Backend& b, const std::filesystem::path& file) {
  const Json j = Json::parse_file(file);
  auto cov = from_oracle(j);
  INFO(b.name() << " " << file.filename().string() << " (" << cov->name() << ")");
  const MatrixXd Xh = j.at("X").matrix(), X2h = j.at("X2").matrix();
  const auto X = b.upload(Xh), X2 = b.upload(X2h);
  const Eigen::Index n = Xh.rows(), m = X2h.rows(), q = Xh.cols();
  const double tol = 1e-13;

  // Blocks and diagonal.
  auto K = b.allocate(n, n);
  cov->square(b, X, K);
  const MatrixXd Kxx_oracle = j.at("K_XX_block").at("value").matrix();
  CHECK(normwise(b.download(K).topLeftCorner(20, 20), Kxx_oracle) <= tol);
  auto K2 = b.allocate(n, m);
  cov->cross(b, X, X2, K2);
  const MatrixXd Kxx2_oracle = j.at("K_XX2_block").at("value").matrix();
  CHECK(normwise(b.download(K2).topLeftCorner(20, 50), Kxx2_oracle) <= tol);
  auto d = b.allocate(n, 1);
  cov->diag(b, X, d);
  CHECK(normwise(b.download(d), j.at("diagK").at("value").vector()) <= tol);

  // Parameter gradients, natural units: ours are d/d log theta = theta d/d theta.
  const VectorXd theta = natural(*cov);
  const auto G = b.upload(j.at("covGrad").matrix());
  VectorXd gp = VectorXd::Zero(cov->num_params());
  cov->square_gradient(b, X, G, nullptr, gp);
  CHECK(normwise(gp.cwiseQuotient(theta), j.at("grad_params_XX").at("natural").vector()) <= tol);
  const auto G2 = b.upload(j.at("covGrad2").matrix());
  VectorXd gp2 = VectorXd::Zero(cov->num_params());
  cov->cross_gradient(b, X, X2, G2, nullptr, nullptr, gp2);
  CHECK(normwise(gp2.cwiseQuotient(theta), j.at("grad_params_XX2").at("natural").vector()) <= tol);
  // GPmat's "transformed" gradients use exp for every parameter but rbfard's scales, where
  // they agree with ours directly.
  if (j.at("kernel_type").string() != "rbfard")
    CHECK(normwise(gp, j.at("grad_params_XX").at("transformed").vector()) <= tol);

  // d k(X[i], X2[j]) / d X[i]: a G with column j all ones picks pair (i, j) in row i.
  const Json& gx = j.at("gradX_block").at("value");
  double worst = 0, scale = 0;
  MatrixXd diff(20, 50 * q), ref(20, 50 * q);
  for (Eigen::Index jj = 0; jj < 50; ++jj) {
    MatrixXd E = MatrixXd::Zero(n, m);
    E.col(jj).setOnes();
    const auto Ej = b.upload(E);
    auto dX = b.upload(MatrixXd::Zero(n, q));
    VectorXd unused = VectorXd::Zero(cov->num_params());
    cov->cross_gradient(b, X, X2, Ej, &dX, nullptr, unused);
    const MatrixXd got = b.download(dX);
    for (Eigen::Index i = 0; i < 20; ++i)
      for (Eigen::Index dd = 0; dd < q; ++dd) {
        const double o = gx[i][jj][dd].number();
        worst = std::max(worst, std::abs(got(i, dd) - o));
        scale = std::max(scale, std::abs(o));
      }
  }
  CHECK((scale == 0 ? worst : worst / scale) <= tol);

  // Total derivative of the diagonal: g = ones, each entry depends on its own row only.
  auto ones = b.upload(MatrixXd::Ones(n, 1));
  auto dXd = b.upload(MatrixXd::Zero(n, q));
  VectorXd unused = VectorXd::Zero(cov->num_params());
  cov->diag_gradient(b, X, ones, &dXd, unused);
  CHECK(normwise(b.download(dXd), j.at("diag_gradX").at("value").matrix()) <= tol);
}

}  // namespace

TEST_CASE("covariances reproduce GPmat's oracle values", "[covariance][oracle]") {
  TCLVM_REQUIRE_SHARED_DATA(data);
  for (auto* b : tclvm::test::test_backends())
    for (const char* f : {"rbfKern.json", "rbfardKern.json", "whiteKern.json", "biasKern.json", "linKern.json"})
      check_oracle(*b, data / "oracles" / f);
}
