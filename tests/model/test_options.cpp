// The typed model choices: every name parses back to its value, and any other text is
// refused naming where it came from and listing the accepted names; ModelSpec::validate
// names a bad field before any data is touched.
#include <catch2/catch.hpp>

#include "model/model_builder.h"
#include "model/options.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;
using Catch::Matchers::Contains;

TEST_CASE("options: each name parses back to its value", "[options]") {
  for (Approximation a : {Approximation::Fitc, Approximation::Full})
    CHECK(parse_approximation(to_string(a), "--approx") == a);
  for (Initialisation i : {Initialisation::Pca, Initialisation::Random})
    CHECK(parse_initialisation(to_string(i), "--init") == i);
  for (Dynamics d : {Dynamics::None, Dynamics::Gp, Dynamics::GpFitc}) CHECK(parse_dynamics(to_string(d), "--dynamics") == d);
  for (Features f : {Features::Pose, Features::CosPhase, Features::SinPhase, Features::GaitStyle, Features::GaitSpeed})
    CHECK(parse_features(to_string(f), "features") == f);
  CHECK(to_string(Features::GaitSpeed) == "gait-speed");
  CHECK(is_gait_style(Features::GaitStyle));
  CHECK(is_gait_style(Features::GaitSpeed));
  CHECK(!is_gait_style(Features::Pose));
  CHECK(to_string(Dynamics::GpFitc) == "gp-fitc");
  CHECK(to_string(Features::CosPhase) == "cos-phase");
  CHECK(to_string(Features::GaitStyle) == "gait-style");
  // The back-constraint kind is parsed with its parameter (BackConstraintSpec::parse, from
  // the same table); its names are what BackConstraintSpec::str writes.
  CHECK(to_string(BackConstraintKind::None) == "none");
  CHECK(to_string(BackConstraintKind::Rbf) == "rbf");
  CHECK(to_string(BackConstraintKind::Mlp) == "mlp");
}

TEST_CASE("options: other text names its origin and the accepted values", "[options]") {
  CHECK_THROWS_WITH(parse_approximation("exact", "m.tclvm: record 'mapping.approx'"),
                    "m.tclvm: record 'mapping.approx' 'exact': accepted fitc, full");
  CHECK_THROWS_WITH(parse_initialisation("PCA", "--init"), "--init 'PCA': accepted pca, random");
  CHECK_THROWS_WITH(parse_dynamics("", "--dynamics"), "--dynamics '': accepted none, gp, gp-fitc");
  CHECK_THROWS_AS(parse_features("tan-phase", "features"), Error);
}

TEST_CASE("ModelSpec::validate names the field before any data is read", "[options][model_builder]") {
  CHECK_NOTHROW(ModelSpec{}.validate());
  for (const auto& kind : ModelSpec::paper_figure_kinds()) CHECK_NOTHROW(ModelSpec::paper_figure(kind).validate());
  ModelSpec lle = ModelSpec::paper_figure("ll");
  lle.locally_linear.dims[2].dim = 3;
  CHECK_THROWS_WITH(lle.validate(), Contains("locally linear prior on dimension 3 names latent dimension 3 of q = 3"));
  lle.locally_linear.dims[2].dim = 1;
  CHECK_THROWS_WITH(lle.validate(), Contains("locally linear prior on dimension 1 given twice"));
  ModelSpec bc = ModelSpec::paper_figure("bc-topology");
  bc.dim_back_constraints[1].inverse_width = 0;
  CHECK_THROWS_WITH(bc.validate(), Contains("back-constraint 1: inverse width must be > 0"));
  bc = ModelSpec::paper_figure("bc-topology");
  bc.back_constraint = BackConstraintSpec::parse("mlp:4");
  CHECK_THROWS_WITH(bc.validate(), Contains("per-dimension back-constraints given together"));
}
