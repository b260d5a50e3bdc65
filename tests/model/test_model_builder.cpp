// The model builder: flag texts, the published configuration and what it builds.
#include <catch2/catch.hpp>

#include "compute/make_backend.h"
#include "model/model_builder.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;

TEST_CASE("back-constraint specs parse and reject bad text", "[model][builder]") {
  CHECK(BackConstraintSpec::parse("none").kind == "none");
  CHECK(BackConstraintSpec::parse("mlp:10").hidden_units == 10);
  CHECK(BackConstraintSpec::parse("rbf:0.001").inverse_width == 0.001);
  for (const char* bad : {"mlp", "mlp:0", "mlp:x", "rbf:-1", "rbf:", "svm:3"})
    CHECK_THROWS_WITH(BackConstraintSpec::parse(bad), Catch::Contains("accepted: none, rbf:INVERSE_WIDTH, mlp:HIDDEN_UNITS"));
}

TEST_CASE("the published Table 1 model builds with MLP back-constraints and per-activity dynamics", "[model][builder]") {
  auto cpu = compute::make_backend("cpu");
  Eigen::MatrixXd Y(60, 4);
  for (Index i = 0; i < 60; ++i) Y.row(i) << std::cos(0.3 * i), std::sin(0.3 * i), std::cos(0.6 * i), 0.1 * i / 60.0;
  Y.rowwise() -= Y.colwise().mean();
  ModelSpec s = ModelSpec::published_table1(3, 10);
  const auto seqs = make_sequences({25, 20, 15}, {"walk", "run", "walk"});
  auto m = build_model(*cpu, s, Y, {}, seqs);
  CHECK(m->free_dims().empty());
  REQUIRE(m->back_constraints().mappings().size() == 1);
  CHECK(m->back_constraints().mappings()[0]->name() == "mlp(H=10)");
  REQUIRE(m->terms().size() == 3);  // mapping, x prior, dynamics
  auto& dyn = dynamic_cast<GpdmPrior&>(*m->terms()[2]);
  CHECK(dyn.activities() == std::vector<std::string>{"walk", "run"});
  CHECK(dyn.config().approx == "fitc");
  Eigen::VectorXd g;
  CHECK(std::isfinite(m->objective(m->params(), &g)));
  s.dynamics = "gp-magic";
  CHECK_THROWS_WITH(build_model(*cpu, s, Y, {}, seqs), Catch::Contains("accepted: none, gp, gp-fitc"));
  s.dynamics = "gp";
  CHECK_THROWS_WITH(build_model(*cpu, s, Y, {}, make_sequences({25}, {"walk"})), Catch::Contains("cover 25 rows"));
}
