// The dynamics fit after training (optimise/dynamics_fit.h): only the dynamics term's own
// parameters move (X, the mapping and the model's fixed names keep their bits), the
// objective falls by what the term gains, train() records it and does it once, so that a
// resumed finished run and a model written and read back do not fit again.
#include <catch2/catch.hpp>

#include <algorithm>

#include "model/latent_variable_model.h"
#include "optimise/dynamics_fit.h"
#include "optimise/train.h"
#include "priors/gpdm_prior.h"
#include "support/backends.h"
#include "support/dynamics_model.h"
#include "support/paths.h"

using namespace tclvm;
using namespace tclvm::model;
using namespace tclvm::optimise;

namespace {
// Two activities' loops in D = 4; the dynamics start at the protocol's hyperparameters
// (white variance 0.95), far above the steps of this latent space.
std::unique_ptr<LatentVariableModel> model_with_dynamics() {
  DynamicsConfig dc;
  dc.inducing = 6;
  dc.hyperprior = false;
  return test::loop_model_with_dynamics(40, 8, dc);
}
Index index_of(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  REQUIRE(it != names.end());
  return static_cast<Index>(it - names.begin());
}
}  // namespace

TEST_CASE("the dynamics fit moves only the dynamics' free parameters and lowers the objective",
          "[optimise][dynamics_fit]") {
  auto m = model_with_dynamics();
  m->fix("dynamics.run.log rbf.inverse_width");
  const auto names = m->full_param_names();
  const Eigen::VectorXd start = m->full_params();
  const double before = m->objective(m->params(), nullptr);
  const DynamicsFit fit = fit_dynamics(*m, 300);
  REQUIRE(fit.ran);
  INFO(fit.summary.brief_report());
  CHECK(fit.after < fit.before - 1);
  const double after = m->objective(m->params(), nullptr);
  // Only the dynamics term moved: the model's objective fell by exactly its gain.
  CHECK(after == Approx(before - (fit.before - fit.after)).epsilon(1e-9));
  const Eigen::VectorXd end = m->full_params();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto k = static_cast<Index>(i);
    const bool dynamics = names[i].rfind("dynamics.", 0) == 0;
    if (!dynamics || names[i] == "dynamics.run.log rbf.inverse_width") CHECK(end[k] == start[k]);
  }
  // The white (noise) variance of each activity fell from its 0.95 start.
  for (const std::string a : {"walk", "run"}) {
    const Index w = index_of(names, "dynamics." + a + ".log white.variance");
    CHECK(end[w] < start[w] - 1);
  }
}

TEST_CASE("the dynamics fit holds free dynamics inducing inputs", "[optimise][dynamics_fit]") {
  DynamicsConfig dc;
  dc.inducing = 6;
  dc.tie_inducing = false;
  auto m = test::loop_model_with_dynamics(40, 8, dc);
  const auto names = m->full_param_names();
  const Eigen::VectorXd start = m->full_params();
  REQUIRE(fit_dynamics(*m, 200).ran);
  const Eigen::VectorXd end = m->full_params();
  Index inducing = 0, moved = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto k = static_cast<Index>(i);
    if (names[i].find(".Z[") != std::string::npos) {
      ++inducing;
      CHECK(end[k] == start[k]);
    } else {
      moved += end[k] != start[k];
    }
  }
  CHECK(inducing == 2 * 6 * 2);  // two activities, M = 6, q = 2
  CHECK(moved > 0);
}

TEST_CASE("the dynamics fit is a no-op without dynamics or with every dynamics parameter fixed",
          "[optimise][dynamics_fit]") {
  auto m = model_with_dynamics();
  m->fix("dynamics.*");
  const Eigen::VectorXd start = m->full_params();
  CHECK_FALSE(fit_dynamics(*m, 100).ran);
  CHECK(m->full_params() == start);
  CHECK_FALSE(fit_dynamics(*model_with_dynamics(), 0).ran);
}

TEST_CASE("train() fits the dynamics once after its run and records it", "[optimise][dynamics_fit][train]") {
  auto m = model_with_dynamics();
  TrainOptions o;
  o.lbfgs.max_iterations = 30;
  o.lbfgs.stop_on_signal = false;
  o.dynamics_fit_iterations = 200;
  const Summary s = train(*m, o);
  CHECK(m->training.dynamics_fit > 0);
  // The recorded objective is the model's after the fit.
  CHECK(m->objective(m->params(), nullptr) == Approx(s.final_objective).epsilon(1e-9));
  CHECK(m->training.objective == s.final_objective);
  // Without the fit the same run ends higher.
  auto plain = model_with_dynamics();
  TrainOptions po = o;
  po.dynamics_fit_iterations = 0;
  const Summary ps = train(*plain, po);
  CHECK(plain->training.dynamics_fit == 0);
  CHECK(s.final_objective < ps.final_objective);
  // Written and read back, then resumed at its end: nothing moves, no second fit.
  const auto file = test::temp_dir("dynamics_fit") / "m.tclvm";
  m->save(file.string());
  auto back = LatentVariableModel::load(test::cpu_backend(), file.string());
  CHECK(back->training.dynamics_fit == m->training.dynamics_fit);
  const Eigen::VectorXd saved = back->full_params();
  train(*back, o);
  CHECK(back->full_params() == saved);
}
