// The locally linear prior as an objective term: its model-file records round-trip exactly.
#include <catch2/catch.hpp>

#include <random>

#include "model/locally_linear_term.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;

TEST_CASE("locally linear term saves and loads its weights exactly", "[model][lle]") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd F(20, 3), X(20, 2);
  for (Index i = 0; i < F.size(); ++i) F.data()[i] = n(rng);
  for (Index i = 0; i < X.size(); ++i) X.data()[i] = n(rng);
  priors::LocallyLinearOptions o;
  o.neighbours = 4;
  LocallyLinearTerm term(priors::LocallyLinearPrior({1}, {priors::locally_linear_weights(F, o)}, 0.5));
  Archive a;
  term.save(a);
  const auto loaded = LocallyLinearTerm::load(a);
  Eigen::VectorXd none;
  CHECK(loaded->evaluate(X, nullptr, none) == term.evaluate(X, nullptr, none));
  CHECK(Eigen::MatrixXd(loaded->prior().weights()[0]) == Eigen::MatrixXd(term.prior().weights()[0]));
  CHECK(loaded->prior().dims() == std::vector<int>{1});
  CHECK_THROWS_WITH(term.set_params(Eigen::VectorXd::Zero(1)), Catch::Contains("no parameters"));
}
