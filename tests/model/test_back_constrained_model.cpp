// The full Table 1 model structure on small data: FITC mapping, MLP and kernel
// back-constraints on chosen latent dimensions, a GPDM prior with two activities.
// Gradients of the whole objective, the constrained columns following their mappings,
// and the model file round trip.
#include <catch2/catch.hpp>

#include <random>

#include "compute/make_backend.h"
#include "constraints/kernel_back_constraint.h"
#include "constraints/mlp_back_constraint.h"
#include "covariance/periodic.h"
#include "covariance/rbf.h"
#include "priors/gpdm_prior.h"
#include "model/latent_variable_model.h"
#include "support/backends.h"
#include "support/paths.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using namespace tclvm::model;

namespace {
// Two "sequences" of a noisy loop in D = 5.
Eigen::MatrixXd data(Index N, unsigned seed, Eigen::VectorXd& phase) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 0.02);
  Eigen::MatrixXd Y(N, 5);
  phase.resize(N);
  for (Index i = 0; i < N; ++i) {
    const double t = 4 * M_PI * i / N;
    phase[i] = std::fmod(t, 2 * M_PI);
    Y.row(i) << std::cos(t), std::sin(t), std::cos(2 * t), 0.5 * std::sin(t) * std::cos(t), 0.3 * std::cos(t);
    for (Index d = 0; d < 5; ++d) Y(i, d) += n(rng);
  }
  Y.rowwise() -= Y.colwise().mean();
  return Y;
}
std::unique_ptr<LatentVariableModel> table1_like_model(const Eigen::MatrixXd& Y, const Eigen::VectorXd& phase) {
  ModelConfig c;
  c.latent_dim = 3;
  c.inducing = 6;
  c.mapping.beta = 50;
  auto m = std::make_unique<LatentVariableModel>(test::cpu_backend(), c, Y, Normalisation{});
  constraints::BackConstraintSet bc;
  bc.add(std::make_unique<constraints::MlpBackConstraint>(std::vector<int>{0, 1}, Y, 3, 7));
  bc.add(std::make_unique<constraints::KernelBackConstraint>(
      std::vector<int>{2}, Eigen::MatrixXd(phase), std::make_unique<covariance::Periodic>(covariance::Periodic::Embedding::Circle, 2.0)));
  m->set_back_constraints(std::move(bc));
  DynamicsConfig dc;
  dc.inducing = 4;
  dc.inverse_width = 0.8;
  dc.rbf_variance = 0.5;
  dc.white_variance = 0.1;
  const Index half = Y.rows() / 2;
  m->add_term(std::make_unique<GpdmPrior>(test::cpu_backend(), dc, make_sequences({half, Y.rows() - half}, {"walk", "run"}), m->X()));
  return m;
}
}  // namespace

TEST_CASE("back-constrained model with dynamics: gradient of the whole objective", "[model][back-constraint][gradient]") {
  Eigen::VectorXd phase;
  const Eigen::MatrixXd Y = data(24, 1, phase);
  auto m = table1_like_model(Y, phase);
  CHECK(m->free_dims().empty());
  // X is no parameter: N*q of them replaced by the mappings' weights.
  CHECK(m->num_params() == m->back_constraints().num_params() + m->terms()[0]->num_params() +
                               m->terms()[1]->num_params() + m->terms()[2]->num_params());
  Eigen::VectorXd t = m->params();
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 0.02);
  for (Index i = 0; i < t.size(); ++i) t[i] += n(rng);
  GradientCheckOptions o;
  o.names = m->param_names();
  o.relative_tolerance = 1e-4;
  // One kernel weight moves a whole latent column (the similarity sums over all points),
  // so the objective is strongly curved in it: a smaller step keeps the central
  // difference's truncation error below the tolerance.
  o.step = 1e-7;
  const auto r = check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return m->objective(th, g); }, t, o);
  INFO(r.report());
  CHECK(r.ok);
}

TEST_CASE("constrained latent columns follow their mappings, free ones stay parameters", "[model][back-constraint]") {
  Eigen::VectorXd phase;
  const Eigen::MatrixXd Y = data(20, 3, phase);
  ModelConfig c;
  c.latent_dim = 3;
  c.inducing = 5;
  LatentVariableModel m(test::cpu_backend(), c, Y, Normalisation{});
  const Eigen::MatrixXd X0 = m.X();
  constraints::BackConstraintSet bc;
  bc.add(std::make_unique<constraints::KernelBackConstraint>(std::vector<int>{1}, Y, std::make_unique<covariance::Rbf>(5, 1.0)));
  m.set_back_constraints(std::move(bc));
  CHECK(m.free_dims() == std::vector<int>{0, 2});
  CHECK((m.X().col(1) - X0.col(1)).norm() < 0.05 * X0.col(1).norm());  // fitted to the PCA start
  Eigen::VectorXd t = m.params();
  t.head(20).array() += 1.0;         // the first free column
  t.segment(40, 20).array() += 0.1;  // the mapping's weights
  m.set_params(t);
  CHECK((m.X().col(0) - (X0.col(0).array() + 1.0).matrix()).norm() < 1e-12);
  Eigen::MatrixXd mapped = m.X();
  m.back_constraints().map(mapped);
  CHECK(mapped == m.X());
  CHECK((m.X().col(1) - X0.col(1)).norm() > 0.01);
}

TEST_CASE("a back-constrained model with dynamics saves and loads exactly", "[model][back-constraint][file]") {
  Eigen::VectorXd phase;
  const Eigen::MatrixXd Y = data(24, 4, phase);
  auto m = table1_like_model(Y, phase);
  Eigen::VectorXd t = m->params();
  t.array() += 0.01;
  Eigen::VectorXd g1, g2;
  const double v1 = m->objective(t, &g1);
  const auto path = (test::temp_dir("bc_model") / "m.tclvm").string();
  m->save(path);
  auto loaded = LatentVariableModel::load(test::cpu_backend(), path);
  CHECK(loaded->num_params() == m->num_params());
  CHECK((loaded->params() - t).norm() == 0.0);
  const double v2 = loaded->objective(t, &g2);
  CHECK(v2 == v1);
  CHECK((g2 - g1).norm() == 0.0);
}

// What training over MPI ranks relies on (lib/parallel): the ranks evaluate a model
// without back-constraints at latent_layout(), and packed_gradient() takes their gradient
// back through the mappings to the one-process gradient.
TEST_CASE("back-constrained model: the latent layout and its gradient in the packed one", "[model][back-constraint][gradient]") {
  Eigen::VectorXd phase;
  const Eigen::MatrixXd Y = data(24, 3, phase);
  auto m = table1_like_model(Y, phase);
  constraints::BackConstraintSet bc;  // dimension 1 free beside constrained 0 and 2
  bc.add(std::make_unique<constraints::MlpBackConstraint>(std::vector<int>{0, 2}, Y, 3, 7));
  m->set_back_constraints(std::move(bc));
  REQUIRE(m->free_dims() == std::vector<int>{1});
  auto unconstrained = LatentVariableModel::from_archive(test::cpu_backend(), m->to_archive());
  unconstrained->set_back_constraints({});
  REQUIRE(unconstrained->full_num_params() == m->latent_layout_size());

  Eigen::VectorXd t = m->params();
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 0.02);
  for (Index i = 0; i < t.size(); ++i) t[i] += n(rng);
  Eigen::VectorXd g, g_latent;
  const double v = m->objective(t, &g);
  const Eigen::VectorXd latent = m->latent_layout();
  CHECK(Eigen::Map<const Eigen::VectorXd>(latent.data(), m->X().size()) ==
        Eigen::Map<const Eigen::VectorXd>(m->X().data(), m->X().size()));
  CHECK(unconstrained->objective(latent, &g_latent) == Approx(v).epsilon(1e-13));
  const Eigen::VectorXd packed = m->packed_gradient(g_latent);
  REQUIRE(packed.size() == g.size());
  CHECK((packed - g).lpNorm<Eigen::Infinity>() <= 1e-12 * g.lpNorm<Eigen::Infinity>());
  CHECK_THROWS_WITH(m->packed_gradient(g), Catch::Contains("latent layout has"));

  // Without back-constraints the latent layout is the packed vector.
  CHECK(unconstrained->latent_layout() == unconstrained->full_params());
}
