// Fixed parameters: names and globs (a name that matches nothing is an error listing the
// names), the free vector the optimiser sees, gradients of a model with some parameters
// fixed against finite differences, and the fixed set saved in the model file.
#include <catch2/catch.hpp>

#include "model/fixed_parameters.h"
#include "priors/gpdm_prior.h"
#include "model/latent_variable_model.h"
#include "support/backends.h"
#include "support/dynamics_model.h"
#include "support/paths.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::model;
using Catch::Matchers::Contains;

namespace {
compute::Backend& cpu() { return test::cpu_backend(); }
// A loop in D = 4 as two sequences of two activities, with a GPDM prior.
std::unique_ptr<LatentVariableModel> model_with_dynamics() {
  DynamicsConfig dc;
  dc.inducing = 4;
  return test::loop_model_with_dynamics(30, 6, dc);
}
Index index_of(const std::vector<std::string>& names, const std::string& n) {
  return static_cast<Index>(std::find(names.begin(), names.end(), n) - names.begin());
}
}  // namespace

TEST_CASE("parameter names match exactly or as globs", "[model][parameters]") {
  CHECK(name_matches("mapping.log white.variance", "mapping.log white.variance"));
  CHECK_FALSE(name_matches("mapping.log white", "mapping.log white.variance"));
  CHECK(name_matches("dynamics.*", "dynamics.walk.log rbf.inverse_width"));
  CHECK(name_matches("*.inverse_width", "dynamics.walk.log rbf.inverse_width"));
  CHECK(name_matches("X[?,1]", "X[7,1]"));
  CHECK_FALSE(name_matches("X[?,1]", "X[17,1]"));
  CHECK(name_matches("X[*,1]", "X[17,1]"));
  CHECK(name_matches("*", ""));
  CHECK_FALSE(name_matches("", "x"));
}

TEST_CASE("fixing removes parameters from the free vector, and a name that matches nothing is an error",
          "[model][parameters][errors]") {
  auto m = model_with_dynamics();
  const auto all = m->param_names();
  const Eigen::VectorXd before = m->params();
  REQUIRE(all == m->full_param_names());
  // The brief's spelling, without the log transform, finds the log parameter.
  m->fix("dynamics.walk.rbf.inverse_width");
  CHECK(m->fixed_names() == std::vector<std::string>{"dynamics.walk.log rbf.inverse_width"});
  CHECK(m->num_params() == static_cast<Index>(all.size()) - 1);
  m->fix("dynamics.run.*");  // Z is tied: the run dynamics' kernel parameters (rbf, white)
  CHECK(m->num_params() == static_cast<Index>(all.size()) - 1 - 3);
  const auto free = m->param_names();
  CHECK(std::find(free.begin(), free.end(), "dynamics.walk.log rbf.inverse_width") == free.end());
  CHECK(std::find(free.begin(), free.end(), "dynamics.walk.log rbf.variance") != free.end());
  // The free entries are the full vector's, in order.
  CHECK(m->params()[index_of(free, "mapping.log rbf.variance")] == before[index_of(all, "mapping.log rbf.variance")]);
  CHECK_THROWS_WITH(m->fix("dynamics.jog.*"), Contains("no parameter is named 'dynamics.jog.*'") &&
                                                  Contains("dynamics.walk.log rbf.variance") &&
                                                  Contains("X[i,d] (60 latent coordinates)"));
  CHECK_THROWS_WITH(m->set_params(Eigen::VectorXd::Zero(3)), Contains("free parameters"));
}

TEST_CASE("gradients of a model with fixed parameters match finite differences", "[model][parameters][gradient]") {
  auto m = model_with_dynamics();
  m->fix("mapping.log rbf.inverse_width");
  m->fix("dynamics.walk.white.variance");
  m->fix("X[?,0]");
  Eigen::VectorXd t = m->params();
  std::srand(5);
  t += 0.05 * Eigen::VectorXd::Random(t.size());
  GradientCheckOptions o;
  o.names = m->param_names();
  const auto r = check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return m->objective(th, g); }, t, o);
  INFO(r.report());
  CHECK(r.ok);
  // The fixed entries never moved, to the bit.
  const auto all = m->full_param_names();
  CHECK(m->full_params()[index_of(all, "mapping.log rbf.inverse_width")] == 0.0);
}

TEST_CASE("the fixed parameters are saved in the model file and come back", "[model][parameters][file]") {
  auto m = model_with_dynamics();
  m->fix("dynamics.*.white.variance");
  const auto path = test::temp_dir("fixed_parameters") / "m.tclvm";
  m->save(path.string());
  auto back = LatentVariableModel::load(cpu(), path.string());
  CHECK(back->fixed_names() == m->fixed_names());
  CHECK(back->param_names() == m->param_names());
  CHECK(back->params() == m->params());
  // A file that names a parameter the model lacks is refused, naming the file.
  Archive a = Archive::load(path.string());
  a.put("parameters.fixed", std::string("mapping.log nothing"));
  CHECK_THROWS_WITH(LatentVariableModel::from_archive(cpu(), a), Contains("no parameter is named 'mapping.log nothing'"));
}
