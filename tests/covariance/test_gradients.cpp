// Every covariance's analytic gradients (wrt X, Z, params; cross, square, diag) against
// central finite differences, on every available backend.
#include <catch2/catch.hpp>

#include "covariance/bias.h"
#include "covariance/linear.h"
#include "covariance/composite.h"
#include "covariance/rbf.h"
#include "covariance/rbf_ard.h"
#include "covariance/white.h"
#include "harness.h"
#include "support/backends.h"

using namespace tclvm::covariance;
using tclvm::test::check_all_gradients;
using tclvm::test::test_backends;

namespace {
Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) r[i++] = x;
  return r;
}
}  // namespace

TEST_CASE("base covariance gradients match finite differences", "[covariance][gradient]") {
  const Rbf rbf(3, 1.7, 0.8);
  const RbfArd ard(3, 0.9, 1.3, vec({0.5, 2.0, 1.1}));
  const White white(3, 0.3);
  const Bias bias(3, 1.4);
  const Linear lin(3, 0.7);
  for (auto* b : test_backends()) {
    for (const Covariance* c : std::initializer_list<const Covariance*>{&rbf, &ard, &white, &bias, &lin}) {
      check_all_gradients(*b, *c, 5, 4, 11);
      check_all_gradients(*b, *c, 1, 3, 12);  // n = 1
    }
  }
}

TEST_CASE("sums and products of covariances have correct gradients", "[covariance][gradient]") {
  const Rbf rbf(2, 2.0, 0.6);
  const RbfArd ard(2, 0.5, 1.2, vec({0.7, 1.9}));
  const White white(2, 0.2);
  const Bias bias(2, 0.9);
  const Linear lin(2, 1.3);
  auto s = make_sum({&rbf, &lin, &bias, &white});
  auto p = make_product({&rbf, &lin});
  auto p3 = make_product({&ard, &bias, &lin});
  auto nested = make_sum({p.get(), &white, p3.get()});
  auto pw = make_product({&white, &rbf});  // white in a product: square and diag only
  CHECK(s->name() == "sum(rbf,linear,bias,white)");
  CHECK(s->num_params() == 5);
  CHECK(nested->num_params() == 3 + 1 + 6);
  for (auto* b : test_backends())
    for (const Covariance* c : {s.get(), p.get(), p3.get(), nested.get(), pw.get()})
      check_all_gradients(*b, *c, 6, 5, 21);
}
