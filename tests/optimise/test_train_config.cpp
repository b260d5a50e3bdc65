// TrainConfig, what `tclvm train` and Python's tclvm.train share: every bad value names
// its flag and what is accepted; the spec it builds is the one its fields say; its
// training options cut segments at the checkpoints (exact resumption).
#include <catch2/catch.hpp>

#include "compute/make_backend.h"
#include "priors/gpdm_prior.h"
#include "optimise/train_config.h"
#include "data/normalisation.h"
#include "model/model_builder.h"
#include "util/error.h"

using namespace tclvm;
using Catch::Matchers::Contains;
using optimise::TrainConfig;

TEST_CASE("TrainConfig rejects bad values naming the flag", "[optimise][train_config]") {
  const auto fails_with = [](auto change, const std::string& message, bool labels = false) {
    TrainConfig c;
    change(c);
    CHECK_THROWS_WITH(c.validate(labels), Contains(message));
  };
  CHECK_NOTHROW(TrainConfig{}.validate());
  fails_with([](TrainConfig& c) { c.latent_dim = 0; }, "--latent-dim 0: must be >= 1");
  fails_with([](TrainConfig& c) { c.inducing = -2; }, "--inducing -2: must be >= 1");
  fails_with([](TrainConfig& c) { c.iterations = 0; }, "--iterations 0: must be in [1, ");
  fails_with([](TrainConfig& c) { c.checkpoint_every = -1; }, "--checkpoint-every -1: must be >= 0 (0: only at the end)");
  fails_with([](TrainConfig& c) { c.beta = std::nan(""); }, "--beta nan: must be in [1e-8, 1e8]");
  fails_with([](TrainConfig& c) { c.approx = "exact"; }, "--approx 'exact': accepted fitc, full");
  fails_with([](TrainConfig& c) { c.init = "lle"; }, "--init 'lle': accepted pca, random");
  fails_with([](TrainConfig& c) { c.dynamics = "lds"; }, "--dynamics 'lds': accepted none, gp, gp-fitc");
  fails_with([](TrainConfig& c) { c.dynamics_diff = true; }, "need --dynamics gp or gp-fitc");
  fails_with([](TrainConfig&) {}, "need --dynamics gp or gp-fitc", true);
  fails_with([](TrainConfig& c) { c.back_constraint = "mlp"; }, "mlp:HIDDEN_UNITS");
  fails_with([](TrainConfig& c) { c.kernel = "sum(rbf,matern)"; }, "--kernel 'sum(rbf,matern)': ");
  fails_with([](TrainConfig& c) { c.restart_every = -2; }, "--restart-every -2: must be >= 0");
  fails_with([](TrainConfig& c) { c.optimiser = "lbfgsb"; }, "--optimiser 'lbfgsb': accepted auto, nlopt, eigen");
  fails_with([](TrainConfig& c) { c.restart_every = 0, c.checkpoint_every = 50; },
             "--checkpoint-every 50 with --restart-every 0: checkpoints are written where L-BFGS restarts");
  fails_with([](TrainConfig& c) { c.restart_every = 40, c.checkpoint_every = 100; },
             "--checkpoint-every 100 is not a multiple of --restart-every 40");
}

TEST_CASE("TrainConfig's L-BFGS restarts: --restart-every, else --checkpoint-every, else 100", "[optimise][train_config]") {
  TrainConfig c;
  CHECK(c.train_options("").lbfgs.segment_length == TrainConfig::kDefaultSegmentLength);
  c.checkpoint_every = 30;
  CHECK(c.train_options("m").lbfgs.segment_length == 30);
  c.restart_every = 10;
  CHECK(c.train_options("m").lbfgs.segment_length == 10);
  c.checkpoint_every = 0;
  c.restart_every = 0;  // one run, as the experiment drivers train
  CHECK_NOTHROW(c.validate());
  CHECK(c.train_options("").lbfgs.segment_length == 0);
}

TEST_CASE("TrainConfig's --optimiser picks the L-BFGS engine, auto by default", "[optimise][train_config]") {
  TrainConfig c;
  CHECK(c.train_options("").lbfgs.engine == optimise::LbfgsEngine::Auto);
  for (const auto& [engine, name] : optimise::kLbfgsEngineNames) {
    c.optimiser = std::string(name);
    CHECK_NOTHROW(c.validate());
    CHECK(c.train_options("").lbfgs.engine == engine);
  }
}

TEST_CASE("TrainConfig builds the model its fields describe", "[optimise][train_config]") {
  TrainConfig c;
  c.latent_dim = 2;
  c.inducing = 12;
  c.kernel = "sum(rbf,white)";
  c.dynamics = "gp";
  c.dynamics_diff = true;
  c.back_constraint = "mlp:4";
  c.no_hyperprior = true;
  c.checkpoint_every = 5;
  c.iterations = 30;
  const model::ModelSpec s = c.model_spec();
  CHECK(s.model.latent_dim == 2);
  CHECK(s.model.mapping.kernel == "sum(rbf,white)");
  CHECK_FALSE(s.model.mapping.hyperprior);
  CHECK_FALSE(s.dynamics_config.hyperprior);  // --no-hyperprior drops every GP's
  CHECK(s.model.x_prior_variance == 1);
  CHECK(s.dynamics_config.difference);
  CHECK(s.back_constraint.hidden_units == 4);
  const optimise::TrainOptions o = c.train_options("m.tclvm");
  CHECK(o.lbfgs.max_iterations == 30);
  CHECK(o.lbfgs.segment_length == 5);
  CHECK(o.lbfgs.checkpoint_every == 5);
  CHECK(o.checkpoint_path == "m.tclvm");

  auto backend = compute::make_backend("cpu");
  Eigen::MatrixXd Y = Eigen::MatrixXd::Random(40, 5) * 3;
  Y.col(2).array() += 10;
  const auto m = c.build(*backend, Y, {25, 15}, {"walk", "run"});
  CHECK(m->config().inducing == 12);
  CHECK(m->terms().size() == 3);  // mapping, x_prior, dynamics
  // Normalised per column as lib/data does: zero mean, unit standard deviation.
  CHECK(m->Y().colwise().mean().cwiseAbs().maxCoeff() < 1e-12);
  CHECK(m->normalisation().bias(2) == Approx(Y.col(2).mean()).epsilon(1e-14));
  CHECK_THROWS_WITH(c.build(*backend, Y, {25, 10}, {"walk", "run"}), Contains("35 rows, the data has 40"));
  c.no_latent_prior = true;  // the authors' objective: mapping and dynamics only
  const auto authors = c.build(*backend, Y, {25, 15}, {"walk", "run"});
  REQUIRE(authors->terms().size() == 2);
  CHECK(authors->terms()[1]->name() == "dynamics");
}

TEST_CASE("TrainConfig::published_table1 builds the missing_data driver's model byte for byte",
          "[optimise][train_config]") {
  // Raw data of two activities; TrainConfig::build normalises it as the protocol does.
  Eigen::MatrixXd Y(70, 4);
  for (Eigen::Index i = 0; i < 70; ++i)
    Y.row(i) << 3 * std::cos(0.3 * i), std::sin(0.3 * i) + 2, std::cos(0.6 * i), 0.01 * i;
  const std::vector<Eigen::Index> lengths = {30, 25, 15};
  const std::vector<std::string> activities = {"walk", "run", "walk"};
  auto backend = compute::make_backend("cpu");
  for (const auto& [q, M] : {std::pair<Eigen::Index, Eigen::Index>{3, 20}, {4, 12}}) {
    const TrainConfig c = TrainConfig::published_table1(q, M);
    CHECK_NOTHROW(c.validate(true));
    CHECK(c.no_latent_prior);
    CHECK(c.no_hyperprior);
    CHECK(c.back_constraint == "mlp:10");
    CHECK(c.dynamics == "gp-fitc");
    CHECK(c.train_options("").lbfgs.segment_length == 0);  // one L-BFGS run, as the driver's TrainOptions
    CHECK(c.train_options("").lbfgs.segment_length == optimise::TrainOptions{}.lbfgs.segment_length);
    const auto from_config = c.build(*backend, Y, lengths, activities);
    // As experiments/common/gplvm_method.cpp builds it.
    const auto norm = data::Normalisation::fit(Y);
    const auto from_spec = model::build_model(*backend, model::ModelSpec::published_table1(q, M), norm.apply(Y),
                                              model::Normalisation{norm.bias.transpose(), norm.scale.transpose()},
                                              model::make_sequences(lengths, activities));
    CHECK(from_config->to_archive().bytes() == from_spec->to_archive().bytes());
    CHECK(from_config->objective(from_config->params(), nullptr) == from_spec->objective(from_spec->params(), nullptr));
  }
}
