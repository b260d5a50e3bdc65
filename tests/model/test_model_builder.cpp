// The model builder: flag texts, the published configuration and what it builds.
#include <catch2/catch.hpp>

#include "compute/make_backend.h"
#include "model/model_builder.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;

TEST_CASE("back-constraint specs parse and reject bad text", "[model][builder]") {
  CHECK(BackConstraintSpec::parse("none").kind == BackConstraintKind::None);
  CHECK(BackConstraintSpec::parse("mlp:10").kind == BackConstraintKind::Mlp);
  CHECK(BackConstraintSpec::parse("rbf:0.5").kind == BackConstraintKind::Rbf);
  CHECK(BackConstraintSpec::parse("mlp:10").hidden_units == 10);
  CHECK(BackConstraintSpec::parse("rbf:0.001").inverse_width == 0.001);
  for (const char* bad : {"mlp", "mlp:0", "mlp:x", "rbf:-1", "rbf:", "svm:3", "none:3"})
    CHECK_THROWS_WITH(BackConstraintSpec::parse(bad), Catch::Contains("accepted: none, rbf:INVERSE_WIDTH, mlp:HIDDEN_UNITS"));
  // The message names the flag (or what the caller says it came from) and quotes the text.
  CHECK_THROWS_WITH(BackConstraintSpec::parse("svm:3"), Catch::StartsWith("--back-constraint 'svm:3': unknown kind 'svm'"));
  CHECK_THROWS_WITH(BackConstraintSpec::parse("mlp", "record 'bc'"), Catch::StartsWith("record 'bc' 'mlp': no parameter"));
  // str() writes the flag text back (messages quote it), and parses to the same spec.
  for (const char* text : {"none", "mlp:10", "rbf:0.5"}) {
    const BackConstraintSpec s = BackConstraintSpec::parse(text);
    CHECK(BackConstraintSpec::parse(s.str()).kind == s.kind);
    CHECK(BackConstraintSpec::parse(s.str()).hidden_units == s.hidden_units);
    CHECK(BackConstraintSpec::parse(s.str()).inverse_width == s.inverse_width);
  }
  CHECK(BackConstraintSpec::parse("mlp:10").str() == "mlp:10");
}

TEST_CASE("a back-constraint on every dimension and per-dimension ones together are refused, quoting the spec",
          "[model][builder][errors]") {
  auto cpu = compute::make_backend("cpu");
  Eigen::MatrixXd Y(30, 3);
  for (Index i = 0; i < 30; ++i) Y.row(i) << std::cos(0.3 * i), std::sin(0.3 * i), 0.1 * i;
  ModelSpec s;
  s.model.latent_dim = 2;
  s.model.inducing = 10;
  s.back_constraint = BackConstraintSpec::parse("mlp:4");
  DimBackConstraintSpec d;
  d.dims = {0};
  s.dim_back_constraints = {d};
  CHECK_THROWS_WITH(build_model(*cpu, s, Y, {}, make_sequences({30}, {"walk"})),
                    Catch::Contains("back-constraint 'mlp:4' on every dimension and per-dimension back-constraints"));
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
  // The authors' objective: the mapping and the dynamics, no latent prior, no hyperpriors.
  REQUIRE(m->terms().size() == 2);
  CHECK(m->terms()[0]->kind() == "gp_mapping");
  CHECK_FALSE(m->mapping().config().hyperprior);
  auto& dyn = dynamic_cast<GpdmPrior&>(*m->terms()[1]);
  CHECK_FALSE(dyn.config().hyperprior);
  CHECK(dyn.activities() == std::vector<std::string>{"walk", "run"});
  CHECK(dyn.config().approx == Approximation::Fitc);
  Eigen::VectorXd g;
  CHECK(std::isfinite(m->objective(m->params(), &g)));
  // An unknown dynamics is refused where text becomes a ModelSpec (its one parser).
  CHECK_THROWS_WITH(parse_dynamics("gp-magic", "--dynamics"), Catch::Contains("'gp-magic': accepted none, gp, gp-fitc"));
  s.dynamics = Dynamics::Gp;
  CHECK_THROWS_WITH(build_model(*cpu, s, Y, {}, make_sequences({25}, {"walk"})), Catch::Contains("cover 25 rows"));
}
