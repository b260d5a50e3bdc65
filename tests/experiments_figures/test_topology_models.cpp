// The topologically constrained models of the paper's Figs. 2-3 on tiny generated gait:
// each kind builds with the structure it names, its objective gradient is exact, the
// summed-feature kernel back-constraint (periodic + transition) is exact and survives the
// model file, and a run -> walk simulation from the hybrid model ends among the walks.
#include <catch2/catch.hpp>

#include "compute/make_backend.h"
#include "constraints/kernel_back_constraint.h"
#include "covariance/periodic.h"
#include "covariance/transition.h"
#include "data/gait_criteria.h"
#include "data/gait_cycles.h"
#include "data/heading_frame.h"
#include "data/generated.h"
#include "data/normalisation.h"
#include "infer/model_simulation.h"
#include "model/locally_linear_term.h"
#include "model/model_info.h"
#include "mocap/pose59_heading.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "support/paths.h"
#include "synth/gait.h"
#include "util/error.h"
#include "util/gradient_check.h"

using namespace tclvm;
using Eigen::Index;

namespace {
struct Tiny {
  data::Dataset data;  // whole trials, for the gait profiles
  data::GaitCycleSet set;
  data::Normalisation norm;
  std::vector<model::Sequence> sequences;
  model::GaitKnowledge gait;
};

Tiny tiny_gait(int walks, int runs) {
  synth::GaitOptions g;
  g.walk_trials = walks;
  g.run_trials = runs;
  Tiny t;
  t.data = data::dataset_from_gait(synth::generate_gait(g));
  t.set = data::gait_cycles(t.data, 1);
  t.norm = data::Normalisation::fit(t.set.Y);
  t.sequences = model::make_sequences(std::vector<Index>(t.set.lengths.begin(), t.set.lengths.end()), t.set.activities);
  t.gait.phase = t.set.phase;
  t.gait.transitions = {std::vector<Index>(t.set.right_contacts.begin(), t.set.right_contacts.end()),
                        std::vector<Index>(t.set.left_contacts.begin(), t.set.left_contacts.end())};
  return t;
}

std::unique_ptr<model::LatentVariableModel> build(compute::Backend& b, const model::ModelSpec& spec, const Tiny& t) {
  return model::build_model(b, spec, t.norm.apply(t.set.Y),
                            model::Normalisation{t.norm.bias.transpose(), t.norm.scale.transpose()}, t.sequences,
                            t.gait);
}

std::unique_ptr<model::LatentVariableModel> build(compute::Backend& b, const std::string& kind, const Tiny& t) {
  return build(b, model::ModelSpec::paper_figure(kind), t);
}

// The model's whole objective against finite differences, every parameter named.
void check_objective_gradient(model::LatentVariableModel& m) {
  GradientCheckOptions o;
  o.names = m.param_names();
  o.relative_tolerance = 1e-4;
  o.absolute_tolerance = 1e-6;
  const auto r = check_gradient([&](const Eigen::VectorXd& th, Eigen::VectorXd* g) { return m.objective(th, g); },
                                m.params(), o);
  INFO(r.report(10));
  CHECK(r.ok);
}

// The mapping's gradient at p against finite differences, through a quadratic of the latent
// points X (q columns): L = sum W X + |X|^2 / 2.
void check_mapping_gradient(const constraints::KernelBackConstraint& k, const Eigen::VectorXd& p, Index q) {
  const Index N = k.num_points();
  const Eigen::MatrixXd W = Eigen::MatrixXd::Random(N, q);
  auto f = [&](const Eigen::VectorXd& theta, Eigen::VectorXd* g) {
    constraints::KernelBackConstraint m = k;
    m.set_params(theta);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(N, q);
    m.map(X);
    if (g) {
      g->setZero(theta.size());
      m.gradient(W + X, *g);
    }
    return (W.array() * X.array()).sum() + 0.5 * X.squaredNorm();
  };
  const auto r = check_gradient(f, p);
  INFO(r.report(5));
  CHECK(r.ok);
}

const model::LocallyLinearTerm* lle_term(const model::LatentVariableModel& m) {
  for (const auto& term : m.terms())
    if (auto* l = dynamic_cast<const model::LocallyLinearTerm*>(term.get())) return l;
  return nullptr;
}
}  // namespace

TEST_CASE("every Fig. 2-3 model kind builds with its priors, back-constraints and dynamics", "[figures][builder]") {
  auto cpu = compute::make_backend("cpu");
  const Tiny t = tiny_gait(2, 2);
  REQUIRE(t.set.right_contacts.size() >= 4);
  REQUIRE(!t.set.left_contacts.empty());
  for (const auto& kind : model::ModelSpec::paper_figure_kinds()) {
    INFO(kind);
    auto m = build(*cpu, kind, t);
    const bool ll = kind.rfind("ll", 0) == 0 || kind == "hybrid";
    CHECK((lle_term(*m) != nullptr) == ll);
    const auto& bc = m->back_constraints().mappings();
    if (kind == "bc-rbf") {
      REQUIRE(bc.size() == 1);
      CHECK(bc[0]->dims() == std::vector<int>{0, 1, 2});
    } else if (kind.rfind("bc-topology", 0) == 0) {
      REQUIRE(bc.size() == 3);
      const auto& cosmap = dynamic_cast<const constraints::KernelBackConstraint&>(*bc[1]);
      CHECK(cosmap.name().find("periodic") != std::string::npos);
      CHECK(cosmap.num_terms() == (kind == "bc-topology" ? 1 : 2));
      // (f): the transitions replace the other similarities at the contacts, and their frame
      // index keeps the trials apart (no gate reaches across a trial's boundary).
      const bool replace = kind == "bc-topology-transitions";
      CHECK((cosmap.combination() == constraints::KernelBackConstraint::Combination::TransitionsReplace) == replace);
      if (replace) {
        CHECK(cosmap.name() == "kernel(periodic_cos|transition)");
        const Eigen::MatrixXd& frame = cosmap.term_features(1);
        const Index second = t.sequences[1].start;
        CHECK(frame(second, 0) - frame(second - 1, 0) >= 15);  // 10 widths of 1 / sqrt(0.5)
        CHECK(frame(second + 1, 0) - frame(second, 0) == 1);
      }
    } else if (kind == "hybrid") {
      REQUIRE(bc.size() == 2);
      // The hybrid's similarities add, on the row index (what its simulations were measured with).
      const auto& cosmap = dynamic_cast<const constraints::KernelBackConstraint&>(*bc[0]);
      CHECK(cosmap.combination() == constraints::KernelBackConstraint::Combination::Sum);
      CHECK(cosmap.term_features(1)(t.sequences[1].start, 0) == double(t.sequences[1].start));
      CHECK(m->free_dims() == std::vector<int>{0});
      CHECK(lle_term(*m)->prior().dims() == std::vector<int>{0});
    } else if (kind == "gpdm") {
      CHECK(bc.empty());
    } else {
      CHECK(bc.empty());
      CHECK(lle_term(*m)->prior().dims() == std::vector<int>{0, 1, 2});
    }
    // Phase dimensions start on the circle: x1 ~ cos(phase), x2 ~ sin(phase).
    if (kind != "gpdm" && kind != "ll" && kind != "bc-rbf") {
      const Eigen::VectorXd c = t.set.phase.array().cos();
      const Eigen::VectorXd x1 = m->X().col(1).array() - m->X().col(1).mean();
      const Eigen::VectorXd cc = c.array() - c.mean();
      CHECK(x1.dot(cc) / (x1.norm() * cc.norm()) > 0.95);
    }
    auto& dyn = infer::model_dynamics(*m);
    CHECK(dyn.activities() == std::vector<std::string>{"walk", "run"});
    Eigen::VectorXd g;
    CHECK(std::isfinite(m->objective(m->params(), &g)));
    CHECK(g.allFinite());
  }
  CHECK_THROWS_WITH(model::ModelSpec::paper_figure("ll-magic"), Catch::Contains("accepted: gpdm, ll, ll-topology"));
  // Topology without the gait knowledge is an error naming what is missing.
  CHECK_THROWS_WITH(model::build_model(*cpu, model::ModelSpec::paper_figure("bc-topology"), t.norm.apply(t.set.Y), {},
                                       t.sequences),
                    Catch::Contains("needs the gait knowledge"));
  // Unknown features are refused where text becomes a ModelSpec (their one parser).
  CHECK_THROWS_WITH(model::parse_features("tan-phase", "features"), Catch::Contains("accepted pose, cos-phase, sin-phase"));
}

TEST_CASE("the topology-with-transitions models have exact objective gradients", "[figures][gradient]") {
  auto cpu = compute::make_backend("cpu");
  const Tiny t = tiny_gait(1, 1);
  for (const char* kind : {"ll-topology-transitions", "bc-topology-transitions", "hybrid"}) {
    INFO(kind);
    auto m = build(*cpu, kind, t);
    check_objective_gradient(*m);
  }
}

TEST_CASE("a kernel back-constraint sums similarities on different features, exactly", "[figures][kbr][gradient]") {
  const Index N = 20;
  Eigen::MatrixXd phase(N, 1), frame(N, 1);
  for (Index i = 0; i < N; ++i) phase(i, 0) = 0.7 * i, frame(i, 0) = double(i);
  const std::vector<std::vector<double>> sets = {{2, 12}, {7, 17}};
  std::vector<constraints::SimilarityTerm> terms;
  terms.push_back({phase, std::make_unique<covariance::Periodic>(covariance::Periodic::Embedding::Cos, 2.0)});
  terms.push_back({frame, std::make_unique<covariance::TransitionSimilarity>(sets, 0.5, 1.0)});
  constraints::KernelBackConstraint kbr({0, 2}, std::move(terms));
  CHECK(kbr.num_terms() == 2);
  // K is the sum of the two similarity matrices, computed independently here.
  const auto rbf = [](double a, double b, double w) { return std::exp(-0.5 * w * (a - b) * (a - b)); };
  const auto phi = [&](double t, const std::vector<double>& s) {
    double v = 0;
    for (double c : s) v += rbf(t, c, 0.5);
    return v;
  };
  for (auto [i, j] : {std::pair<Index, Index>{2, 12}, {3, 9}, {7, 7}}) {
    double trans = 0;
    for (const auto& s : sets) trans += phi(double(i), s) * phi(double(j), s);
    const double expect = rbf(std::cos(0.7 * i), std::cos(0.7 * j), 2.0) + trans;
    CHECK(std::abs(kbr.similarity_matrix()(i, j) - expect) < 1e-12);
  }
  Eigen::VectorXd p0 = Eigen::VectorXd::Random(kbr.num_params());
  check_mapping_gradient(kbr, p0, 3);
  // map_new on the training features (side by side) reproduces map().
  constraints::KernelBackConstraint fitted = kbr;
  fitted.set_params(p0);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(N, 3);
  fitted.map(X);
  Eigen::MatrixXd both(N, 2);
  both << phase, frame;
  const Eigen::MatrixXd Xn = fitted.map_new(both);
  CHECK((Xn.col(0) - X.col(0)).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((Xn.col(1) - X.col(2)).cwiseAbs().maxCoeff() < 1e-10);
  CHECK_THROWS_WITH(fitted.map_new(phase), Catch::Contains("expected 2"));
  // Terms must agree on the number of points.
  std::vector<constraints::SimilarityTerm> bad;
  bad.push_back({phase, std::make_unique<covariance::Periodic>()});
  bad.push_back({Eigen::MatrixXd(frame.topRows(5)), std::make_unique<covariance::TransitionSimilarity>(sets)});
  CHECK_THROWS_WITH(constraints::KernelBackConstraint({0}, std::move(bad)), Catch::Contains("term 1: features have 5 rows"));
}

// Eq. 6 added to another similarity is Phi Phi^T, a column per transition set: a common
// offset for every frame of a set, which leaves their distances as the other similarity
// makes them. Replacing the other at the transition frames puts a set's frames at one
// point, whatever the mapping's weights.
TEST_CASE("transitions replacing a similarity put every frame of a set at one latent point", "[figures][kbr]") {
  // Contacts 15 frames apart: every RBF of width 1.4 frames is below 1e-24 at the next one.
  const Index N = 60;
  Eigen::MatrixXd phase(N, 1), frame(N, 1);
  for (Index i = 0; i < N; ++i) phase(i, 0) = 0.21 * i, frame(i, 0) = double(i);
  const std::vector<std::vector<double>> sets = {{5, 35}, {20, 50}};
  const auto make = [&](constraints::KernelBackConstraint::Combination c) {
    std::vector<constraints::SimilarityTerm> terms;
    terms.push_back({phase, std::make_unique<covariance::Periodic>(covariance::Periodic::Embedding::Cos, 2.0)});
    terms.push_back({frame, std::make_unique<covariance::TransitionSimilarity>(sets, 0.5, 1.0)});
    constraints::KernelBackConstraint k({0}, std::move(terms), c);
    k.set_params(Eigen::VectorXd::Random(k.num_params()));
    return k;
  };
  using C = constraints::KernelBackConstraint::Combination;
  const auto replace = make(C::TransitionsReplace), sum = make(C::Sum);
  CHECK(replace.name() == "kernel(periodic_cos|transition)");
  CHECK(sum.name() == "kernel(periodic_cos+transition)");
  // The gate: 0 at a transition frame, 1 - exp(-0.25 d^2) d frames from one, near 1 far away.
  const covariance::TransitionSimilarity trans(sets, 0.5, 1.0);
  const Eigen::VectorXd g = trans.gate(frame);
  CHECK(g[5] == 0.0);
  CHECK(g[50] == 0.0);
  CHECK(g[6] == Approx(1 - std::exp(-0.25)).epsilon(1e-9));
  CHECK(g[33] == Approx(1 - std::exp(-1.0)).epsilon(1e-9));
  CHECK(g[12] > 0.99);
  // K(i, j) = g_i g_j K_periodic(i, j) + K_transition(i, j), computed independently.
  const auto rbf = [](double a, double b, double w) { return std::exp(-0.5 * w * (a - b) * (a - b)); };
  const auto phi = [&](double t, const std::vector<double>& s) {
    double v = 0;
    for (double c : s) v += rbf(t, c, 0.5);
    return v;
  };
  for (auto [i, j] : {std::pair<Index, Index>{5, 35}, {6, 9}, {12, 12}, {33, 50}}) {
    double tr = 0;
    for (const auto& s : sets) tr += phi(double(i), s) * phi(double(j), s);
    const double expect = g[i] * g[j] * rbf(std::cos(0.21 * i), std::cos(0.21 * j), 2.0) + tr;
    CHECK(std::abs(replace.similarity_matrix()(i, j) - expect) < 1e-12);
  }
  // Mapped: one point per set with the transitions replacing, apart with them added.
  Eigen::MatrixXd Xr = Eigen::MatrixXd::Zero(N, 1), Xs = Xr;
  replace.map(Xr);
  sum.map(Xs);
  for (const auto& set : sets) {
    for (double f : set) CHECK(std::abs(Xr(Index(f), 0) - Xr(Index(set[0]), 0)) < 1e-12);
    CHECK(std::abs(Xs(Index(set[1]), 0) - Xs(Index(set[0]), 0)) > 1e-3);
  }
  CHECK(std::abs(Xr(5, 0) - Xr(20, 0)) > 1e-3);  // the two sets stay apart
  // map_new on the training features reproduces map(); the gradient is exact.
  Eigen::MatrixXd both(N, 2);
  both << phase, frame;
  CHECK((replace.map_new(both) - Xr).cwiseAbs().maxCoeff() < 1e-10);
  check_mapping_gradient(replace, replace.params(), 1);
  // It needs exactly one transition similarity among the terms.
  std::vector<constraints::SimilarityTerm> none;
  none.push_back({phase, std::make_unique<covariance::Periodic>()});
  CHECK_THROWS_WITH(constraints::KernelBackConstraint({0}, std::move(none), C::TransitionsReplace),
                    Catch::Contains("needs a transition similarity term, none of the 1 is"));
  std::vector<constraints::SimilarityTerm> two;
  two.push_back({frame, std::make_unique<covariance::TransitionSimilarity>(sets)});
  two.push_back({frame, std::make_unique<covariance::TransitionSimilarity>(sets)});
  CHECK_THROWS_WITH(constraints::KernelBackConstraint({0}, std::move(two), C::TransitionsReplace),
                    Catch::Contains("terms 0 and 1 are"));
  CHECK_THROWS_WITH(trans.gate(both), Catch::Contains("one column, got 2"));
  // And a spec asking for it without the transitions is refused by name.
  auto spec = model::ModelSpec::paper_figure("bc-topology");
  spec.dim_back_constraints[0].transitions_replace = true;
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("back-constraint 0: transitions replacing the similarity"));
}

TEST_CASE("a model with summed back-constraints saves and loads to the same latent points and objective", "[figures][io]") {
  auto cpu = compute::make_backend("cpu");
  const Tiny t = tiny_gait(1, 1);
  auto m = build(*cpu, "bc-topology-transitions", t);
  Eigen::VectorXd theta = m->params();
  theta += 0.01 * Eigen::VectorXd::Random(theta.size());
  const double value = m->objective(theta, nullptr);
  const auto path = (test::temp_dir("figures-io") / "m.tclvm").string();
  m->save(path);
  auto back = model::LatentVariableModel::load(*cpu, path);
  REQUIRE(back->back_constraints().mappings().size() == 3);
  const auto& sinmap = dynamic_cast<const constraints::KernelBackConstraint&>(*back->back_constraints().mappings()[2]);
  CHECK(sinmap.num_terms() == 2);
  CHECK(sinmap.combination() == constraints::KernelBackConstraint::Combination::TransitionsReplace);
  CHECK_THAT(model::describe_model_file(path),
             Catch::Contains("back-constraint 2: kernel (periodic + transition, the transitions replacing the others "
                             "at their frames) on latent dimension(s) 2"));
  CHECK((back->X() - m->X()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(std::abs(back->objective(back->params(), nullptr) - value) < 1e-8 * std::abs(value));
}

TEST_CASE("simulating the hybrid model from a run towards walking ends among the walks", "[figures][simulate]") {
  auto cpu = compute::make_backend("cpu");
  const Tiny t = tiny_gait(3, 3);
  auto m = build(*cpu, "hybrid", t);
  optimise::TrainOptions o;
  o.lbfgs.max_iterations = 150;
  o.lbfgs.stop_on_signal = false;
  optimise::train(*m, o);
  const Eigen::MatrixXd& X = m->X();
  std::vector<Index> walk, run;
  for (Index r = 0; r < X.rows(); ++r) (t.set.activities[t.set.trial_of_row[r]] == "walk" ? walk : run).push_back(r);
  const auto nearest_is_walk = [&](const Eigen::RowVectorXd& x) {
    double dw = 1e300, dr = 1e300;
    for (Index r : walk) dw = std::min(dw, (X.row(r) - x).squaredNorm());
    for (Index r : run) dr = std::min(dr, (X.row(r) - x).squaredNorm());
    return dw < dr;
  };
  infer::ModelSimulationOptions so;
  so.from = "run";
  so.to = "walk";
  so.steps = 150;
  so.transition_start = 20;
  so.transition_length = 40;
  const auto sim = infer::simulate_model(*m, so);
  REQUIRE(sim.X.rows() == 151);
  REQUIRE(sim.poses.cols() == 59);
  CHECK(sim.X.row(0) == X.row(t.sequences[std::find(t.set.activities.begin(), t.set.activities.end(), "run") -
                                          t.set.activities.begin()].start));
  int walk_tail = 0, run_head = 0;
  for (Index k = 131; k <= 150; ++k) walk_tail += nearest_is_walk(sim.X.row(k));
  for (Index k = 0; k < 20; ++k) run_head += !nearest_is_walk(sim.X.row(k));
  INFO("last 20 steps nearest to walk frames: " << walk_tail << ", first 20 nearest to run frames: " << run_head);
  // Most, not all: the style dimension spreads the trials (16 LLE neighbours), so the
  // nearest training frame of a walk-like point is sometimes a run's; the gait measures
  // below are the judgement that counts.
  CHECK(walk_tail >= 14);
  CHECK(run_head >= 10);
  // The simulation stays where the mapping is confident: its poses are not extrapolated.
  CHECK(sim.variance.tail(20).maxCoeff() < 2 * sim.variance.head(20).maxCoeff());
  // Judged by its gait (forward kinematics of the simulated poses, 30-frame windows): the
  // last windows move like the training walks, not only lie near them. Every Fig. 4
  // criterion but the knee range is checked here; tests/tools/test_cli_figures checks all
  // of them on the figure's own model (6 + 6 trials, 300 iterations, knee range 85 %).
  // This tiny model's walk reaches 77 % of the walks' knee range at its speed (80 %
  // needed): its style dimension holds the generated walks on one curve, so the mapping's
  // mean at the walks' own latent points is their blend (knee range 43-47 deg on the
  // figure's model against 44-58 in the data), and a mean simulation is no better.
  const auto profiles = data::dataset_gait_profiles(t.data);
  data::SimulatedGait g;
  g.windows = data::gait_windows(sim.poses, *t.data.skeleton);
  for (const auto& w : g.windows) g.labels.push_back(data::classify_gait(w, profiles));
  g.frames = sim.poses.rows();
  Eigen::MatrixXd mean;
  Eigen::VectorXd train_var;
  m->predict(X, mean, train_var);
  g.variance_ratio = sim.variance.mean() / train_var.mean();
  REQUIRE(g.windows.size() == 5);
  const auto criteria = data::run_to_walk_criteria(g, profiles);
  REQUIRE(criteria.size() == 6);
  for (const auto& c : criteria) {
    INFO(c.name << ": " << c.detail);
    if (c.name != "walk knee range") CHECK(c.ok);
  }
  so.to = "jump";
  CHECK_THROWS_WITH(infer::simulate_model(*m, so), Catch::Contains("its activities: walk, run"));
}

TEST_CASE("simulation with process noise: sampled steps spread with the dynamics GP's own noise", "[figures][simulate][sample]") {
  // noise "process" draws each step from the mixture's mean step plus white + 1/beta of the
  // dynamics GP (not its predictive variance). With one activity held throughout, the mean
  // step at x[t] is a one-step unsampled simulation from x[t].
  auto cpu = compute::make_backend("cpu");
  const Tiny t = tiny_gait(2, 1);
  auto m = build(*cpu, "hybrid", t);
  auto& gp = infer::model_dynamics(*m).activity_mapping("walk");
  double noise = std::exp(-gp.log_beta());
  const auto names = gp.kernel().param_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].find("white.variance") != std::string::npos) noise += std::exp(gp.kernel().params()[Index(i)]);
  REQUIRE(noise > 0.01);
  infer::ModelSimulationOptions so;
  so.from = so.to = "walk";
  so.steps = 400;
  so.sample = true;
  so.noise = "process";
  so.seed = 3;
  const auto sim = infer::simulate_model(*m, so);
  REQUIRE(sim.X.rows() == 401);
  infer::ModelSimulationOptions one = so;
  one.steps = 1;
  one.sample = false;
  double sum_sq = 0;
  for (Index k = 0; k < so.steps; ++k) {
    one.x0 = Eigen::RowVectorXd(sim.X.row(k));
    const Eigen::RowVectorXd mean = infer::simulate_model(*m, one).X.row(1);
    sum_sq += (sim.X.row(k + 1) - mean).squaredNorm();
  }
  const double spread = sum_sq / double(so.steps * sim.X.cols());
  INFO("process noise " << noise << ", spread of the sampled steps " << spread);
  CHECK(spread == Approx(noise).epsilon(0.15));
  // noise "free": the same noise on the free dimension (the hybrid's style), none on the
  // back-constrained phase dimensions, which follow the mean step exactly.
  so.noise = "free";
  const auto free = infer::simulate_model(*m, so);
  REQUIRE(m->free_dims() == std::vector<int>{0});
  double style_sq = 0, phase_dev = 0;
  for (Index k = 0; k < so.steps; ++k) {
    one.x0 = Eigen::RowVectorXd(free.X.row(k));
    const Eigen::RowVectorXd mean = infer::simulate_model(*m, one).X.row(1);
    style_sq += std::pow(free.X(k + 1, 0) - mean[0], 2);
    phase_dev = std::max(phase_dev, (free.X.row(k + 1).tail(2) - mean.tail(2)).cwiseAbs().maxCoeff());
  }
  INFO("free noise: style spread " << style_sq / double(so.steps) << ", largest phase-dimension deviation " << phase_dev);
  CHECK(style_sq / double(so.steps) == Approx(noise).epsilon(0.2));
  CHECK(phase_dev < 1e-12);
  // A bad noise kind names the accepted ones.
  so.noise = "thermal";
  CHECK_THROWS_WITH(infer::simulate_model(*m, so), Catch::Contains("predictive, process, free"));
}

// Several subjects (figures --subjects K): the hybrid's style prior on the gait style
// (cadence and phase) instead of the poses, which tell people apart more than activities.
TEST_CASE("the gait-style hybrid: cadence per trial, style starting walks apart from runs, exact gradient",
          "[figures][builder][gait-style]") {
  auto cpu = compute::make_backend("cpu");
  Tiny t = tiny_gait(2, 2);
  // One cycle per trial, heel strike to heel strike inclusive: its rows - 1 frames make about
  // one cycle (the strikes fall between frames, so to within a frame's share of the phase).
  long start = 0;
  for (std::size_t i = 0; i < t.set.lengths.size(); start += t.set.lengths[i], ++i) {
    CHECK(t.set.cycle_rate[start] == Approx(1.0 / double(t.set.lengths[i] - 1)).epsilon(0.02));
    CHECK(t.set.cycle_rate[start + t.set.lengths[i] - 1] == t.set.cycle_rate[start]);
  }
  t.gait.cycle_rate = t.set.cycle_rate;
  model::ModelSpec spec = model::ModelSpec::paper_figure("hybrid");
  spec.locally_linear.dims.at(0).features = model::Features::GaitStyle;
  auto m = build(*cpu, spec, t);
  // Runs have the higher cadence, so every run starts above every walk on the style axis.
  double walk_max = -1e300, run_min = 1e300;
  for (Index r = 0; r < m->X().rows(); ++r) {
    if (t.set.activities[t.set.trial_of_row[r]] == "run")
      run_min = std::min(run_min, m->X()(r, 0));
    else
      walk_max = std::max(walk_max, m->X()(r, 0));
  }
  CHECK(run_min > walk_max);
  check_objective_gradient(*m);
  // Without the cadence, or with an absurd one, the builder names what is wrong.
  model::GaitKnowledge no_rate = t.gait;
  no_rate.cycle_rate.resize(0);
  CHECK_THROWS_WITH(model::build_model(*cpu, spec, t.norm.apply(t.set.Y), {}, t.sequences, no_rate),
                    Catch::Contains("needs the cycle rate of every row"));
  model::GaitKnowledge bad_rate = t.gait;
  bad_rate.cycle_rate[3] = std::nan("");
  CHECK_THROWS_WITH(model::build_model(*cpu, spec, t.norm.apply(t.set.Y), {}, t.sequences, bad_rate),
                    Catch::Contains("the cycle rate of row 3"));
}

// The gait style with the trial's speed (Features::GaitSpeed): each trial's mean root step
// per frame, which orders one activity's trials by how fast they go.
TEST_CASE("the gait-speed hybrid: step length per trial, the style prior on cadence and speed, exact gradient",
          "[figures][builder][gait-style]") {
  auto cpu = compute::make_backend("cpu");
  Tiny t = tiny_gait(2, 2);
  // The step length is the trial's mean |(dTX, dTZ)|, the same on each of its rows; a run's
  // is longer than a walk's (generated walks 3-6 km/h, runs 8-11 km/h).
  double walk_max = 0, run_min = 1e300;
  long start = 0;
  for (std::size_t i = 0; i < t.set.lengths.size(); start += t.set.lengths[i], ++i) {
    const long n = t.set.lengths[i];
    double mean = 0;
    for (long r = start; r < start + n; ++r) mean += std::hypot(t.set.Y(r, 50), t.set.Y(r, 51));
    mean /= double(n);
    CHECK(t.set.step_length[start] == Approx(mean).epsilon(1e-12));
    CHECK(t.set.step_length[start + n - 1] == t.set.step_length[start]);
    if (t.set.activities[i] == "run")
      run_min = std::min(run_min, mean);
    else
      walk_max = std::max(walk_max, mean);
  }
  CHECK(run_min > walk_max);
  t.gait.cycle_rate = t.set.cycle_rate;
  t.gait.step_length = t.set.step_length;
  model::ModelSpec spec = model::ModelSpec::paper_figure("hybrid");
  spec.locally_linear.dims.at(0).features = model::Features::GaitSpeed;
  auto m = build(*cpu, spec, t);
  check_objective_gradient(*m);
  // Its LLE weights differ from the cadence-only style's: the speed changes the neighbours.
  model::ModelSpec cadence = spec;
  cadence.locally_linear.dims.at(0).features = model::Features::GaitStyle;
  auto c = build(*cpu, cadence, t);
  CHECK(m->objective(m->params(), nullptr) != c->objective(m->params(), nullptr));
  // Without the step lengths, or with an absurd one, the builder names what is wrong.
  model::GaitKnowledge no_steps = t.gait;
  no_steps.step_length.resize(0);
  CHECK_THROWS_WITH(model::build_model(*cpu, spec, t.norm.apply(t.set.Y), {}, t.sequences, no_steps),
                    Catch::Contains("needs the step length of every row"));
  model::GaitKnowledge bad_step = t.gait;
  bad_step.step_length[5] = 0;
  CHECK_THROWS_WITH(model::build_model(*cpu, spec, t.norm.apply(t.set.Y), {}, t.sequences, bad_step),
                    Catch::Contains("the step length of row 5 is 0"));
}

TEST_CASE("a heading-frame model keeps its frame in the file and simulates the protocol's vector", "[figures][heading]") {
  auto cpu = compute::make_backend("cpu");
  const Tiny t = tiny_gait(2, 2);
  const Eigen::MatrixXd H = data::heading_frame_rows(t.set, t.data);
  REQUIRE(H.rows() == t.set.Y.rows());
  // Each trial's kept rows, turned into its own heading frame: the root steps forward.
  CHECK((H.col(51).array() > 0).all());
  const auto norm = data::Normalisation::fit(H);
  auto m = model::build_model(*cpu, model::ModelSpec::paper_figure("hybrid"), norm.apply(H),
                              model::Normalisation{norm.bias.transpose(), norm.scale.transpose(), model::PoseFrame::Heading},
                              t.sequences, t.gait);
  const auto path = (test::temp_dir("figures-heading") / "h.tclvm").string();
  m->save(path);
  auto back = model::LatentVariableModel::load(*cpu, path);
  CHECK(back->normalisation().pose_frame == model::PoseFrame::Heading);
  CHECK_THAT(model::describe_model_file(path), Catch::Contains("poses in the heading frame"));  // tclvm info
  infer::ModelSimulationOptions so;
  so.from = "run";
  so.to = "walk";
  so.steps = 40;
  const auto sim = infer::simulate_model(*back, so);
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  back->predict(sim.X, mean, var);
  CHECK((sim.poses - mocap::pose59_from_heading_frame(mean, 0)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((sim.poses - mean).cwiseAbs().maxCoeff() > 1e-6);  // the step columns differ
  // What reads the rows as the protocol's vector refuses it, naming the file.
  CHECK_THROWS_WITH(model::require_world_pose_frame(*back, path, "reconstruct"),
                    Catch::Contains(path + ": the model's poses are in the heading frame") &&
                        Catch::Contains("train it with --pose-frame world"));
  CHECK_NOTHROW(model::require_world_pose_frame(*build(*cpu, "hybrid", t), path, "reconstruct"));
  // The heading frame is the 59-dim vector's.
  CHECK_THROWS_WITH(model::build_model(*cpu, model::ModelSpec::paper_figure("gpdm"), norm.apply(H).leftCols(4),
                                       model::Normalisation{{}, {}, model::PoseFrame::Heading}, t.sequences),
                    Catch::Contains("the heading pose frame is the 59-dim pose vector's, the data has 4 columns"));
  // Gait cycles of another data set are refused.
  data::Dataset other = t.data;
  std::swap(other.trials[0], other.trials[1]);
  CHECK_THROWS_WITH(data::heading_frame_rows(t.set, other), Catch::Contains("in the data set,"));
}
