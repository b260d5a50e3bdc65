// The objective's terms run at once (model/objective_term.h, prepare(); util/concurrent_tasks.h):
// the value and every gradient entry are the same to the last bit as one term after another,
// on both backends, and a failing term's error is the one a sequential run meets first.
#include <catch2/catch.hpp>

#include <random>

#include "model/latent_variable_model.h"
#include "priors/gpdm_prior.h"
#include "support/backends.h"
#include "support/concurrency_setting.h"
#include "support/dynamics_model.h"
#include "util/concurrent_tasks.h"
#include "util/error.h"

using namespace tclvm;
using tclvm::test::ConcurrencySetting;
using namespace tclvm::model;
using Catch::Matchers::Contains;

namespace {

struct Evaluation {
  double value, value_only;
  Eigen::VectorXd gradient;
};

Evaluation evaluate(LatentVariableModel& m, const Eigen::VectorXd& theta, bool concurrent) {
  ConcurrencySetting s(concurrent);
  Evaluation e;
  e.value = m.objective(theta, &e.gradient);
  e.value_only = m.objective(theta, nullptr);
  return e;
}

// A term whose task throws `message` (a NumericalError), or succeeds when it is empty; it
// counts its tasks and evaluations.
class ScriptedTerm final : public ParameterFreeTerm {
 public:
  ScriptedTerm(std::string name, std::string message) : message(std::move(message)), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  std::string kind() const override { return "scripted"; }
  double evaluate(const Eigen::MatrixXd&, Eigen::MatrixXd*, Eigen::Ref<Eigen::VectorXd>) override {
    ++evaluations;
    prepared = false;
    return 1.0;
  }
  void prepare(const Eigen::MatrixXd&, bool, std::vector<std::function<void()>>& tasks) override {
    prepared = true;
    tasks.push_back([this] {
      ++tasks_run;
      if (!message.empty()) throw NumericalError(message);
    });
  }
  void discard_prepared() override {
    prepared = false;
    ++discards;
  }
  void save(Archive&) const override {}
  std::string message;
  int tasks_run = 0, evaluations = 0, discards = 0;
  bool prepared = false;

 private:
  std::string name_;
};

}  // namespace

TEST_CASE("terms at once give the objective and its gradient of terms in turn, bit for bit", "[model][threads]") {
  for (compute::Backend* b : test::test_backends()) {
    for (const Approximation approx : {Approximation::Fitc, Approximation::Full}) {
      CAPTURE(b->name(), to_string(approx));
      DynamicsConfig dc;
      dc.approx = approx;
      dc.inducing = 7;
      auto m = test::loop_model_with_dynamics(48, 9, dc, *b);
      std::mt19937 rng(3);
      std::normal_distribution<double> n01(0, 1);
      Eigen::VectorXd theta = m->params();
      for (int point = 0; point < 3; ++point) {
        const Evaluation one = evaluate(*m, theta, false), all = evaluate(*m, theta, true);
        CHECK(one.value == all.value);
        CHECK(one.value_only == all.value_only);
        REQUIRE(one.gradient.size() == all.gradient.size());
        CHECK((one.gradient.array() == all.gradient.array()).all());
        for (Index i = 0; i < theta.size(); ++i) theta[i] += 0.01 * n01(rng);
      }
    }
  }
}

TEST_CASE("a failing term's error is the first in term order, and the next evaluation is whole", "[model][threads]") {
  DynamicsConfig dc;
  dc.inducing = 5;
  auto m = test::loop_model_with_dynamics(30, 6, dc);
  auto* fine = new ScriptedTerm("fine", "");
  auto* first = new ScriptedTerm("first", "first term's failure");
  auto* second = new ScriptedTerm("second", "second term's failure");
  m->add_term(std::unique_ptr<ObjectiveTerm>(fine));
  m->add_term(std::unique_ptr<ObjectiveTerm>(first));
  m->add_term(std::unique_ptr<ObjectiveTerm>(second));
  const Eigen::VectorXd theta = m->params();
  for (const bool concurrent : {false, true}) {
    CAPTURE(concurrent);
    ConcurrencySetting s(concurrent);
    Eigen::VectorXd g;
    REQUIRE_THROWS_WITH(m->objective(theta, &g), Contains("first term's failure"));
    // Every task ran (the second's too); no term kept a prepared result; none was evaluated.
    CHECK(second->tasks_run == first->tasks_run);
    CHECK_FALSE(fine->prepared);
    CHECK_FALSE(second->prepared);
    CHECK(fine->evaluations == 0);
  }
  CHECK(fine->discards == 2);
  // Once the terms stop failing, the same model evaluates whole, alike in both ways, and its
  // terms evaluated on their own (no prepare) add up to the same value: nothing stale is used.
  first->message.clear();
  second->message.clear();
  const Evaluation one = evaluate(*m, theta, false), all = evaluate(*m, theta, true);
  CHECK(one.value == all.value);
  CHECK((one.gradient.array() == all.gradient.array()).all());
  double sum = 0;
  for (const auto& [name, value] : m->term_values()) sum += value;
  CHECK(sum == Approx(one.value_only).epsilon(1e-12));
}

TEST_CASE("a prepared term refuses another X or gradient request, then evaluates afresh", "[model][threads]") {
  DynamicsConfig dc;
  dc.inducing = 5;
  auto m = test::loop_model_with_dynamics(30, 6, dc);
  GpMapping& mapping = m->mapping();
  auto* dynamics = m->find_term<GpdmPrior>();
  REQUIRE(dynamics);
  const Eigen::MatrixXd X = m->X(), other = m->X();
  for (ObjectiveTerm* term : {static_cast<ObjectiveTerm*>(&mapping), static_cast<ObjectiveTerm*>(dynamics)}) {
    CAPTURE(term->name());
    Eigen::VectorXd dparams(term->num_params());
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(X.rows(), X.cols());
    const double alone = term->evaluate(X, &dX, dparams);
    std::vector<std::function<void()>> tasks;
    // Prepared for X with a gradient: another matrix, or no gradient, is refused ...
    term->prepare(X, true, tasks);
    CHECK_THROWS_WITH(term->evaluate(other, &dX, dparams), Contains("another X or gradient request"));
    term->prepare(X, true, tasks);
    CHECK_THROWS_WITH(term->evaluate(X, nullptr, dparams), Contains("another X or gradient request"));
    // ... and the refusal used the promise up: the next evaluate() computes for itself.
    dX.setZero();
    CHECK(term->evaluate(X, &dX, dparams) == alone);
  }
}
