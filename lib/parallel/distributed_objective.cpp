#include "parallel/distributed_objective.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <exception>

#include "util/error.h"

namespace tclvm::parallel {

DistributedObjective::DistributedObjective(const MpiWorld& world, RankObjective& share, Eigen::Index num_params)
    : world_(world), share_(share), theta_(num_params) {}

void DistributedObjective::map_back_constraints(model::LatentVariableModel& model) {
  if (fixed_) throw Error("DistributedObjective::map_back_constraints: call it before hold_fixed");
  if (model.latent_layout_size() != theta_.size())
    throw Error("DistributedObjective::map_back_constraints: the model's latent layout has " +
                std::to_string(model.latent_layout_size()) + " entries, the ranks' " + std::to_string(theta_.size()));
  model_ = &model;
  packed_ = model.full_params();
}

void DistributedObjective::hold_fixed(const model::FixedParameters& fixed, Eigen::VectorXd full) {
  if (full.size() != this->full().size())
    throw Error("DistributedObjective::hold_fixed: the full vector has " + std::to_string(full.size()) +
                " entries, expected " + std::to_string(this->full().size()));
  fixed_ = fixed;
  this->full() = std::move(full);
}

namespace {
// Refused on rank 0, before any rank sees it: a rank's covariance would refuse it alone
// and leave the others waiting in a sum (the one-process objective refuses it too).
void require_finite(const Eigen::VectorXd& v, const std::string& noun, const std::string& of) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw NumericalError(noun + " " + std::to_string(i) + " of " + of + " is not finite (" + std::to_string(v[i]) + ")");
}
}  // namespace

double DistributedObjective::evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  if (!world_.root()) throw Error("DistributedObjective::evaluate: rank 0 drives the evaluations");
  const Eigen::Index expected = fixed_ ? fixed_->num_free() : full().size();
  if (theta.size() != expected)
    throw Error("DistributedObjective: theta has " + std::to_string(theta.size()) + " entries, expected " +
                std::to_string(expected));
  require_finite(theta, "parameter", "theta");
  if (fixed_)
    fixed_->scatter(theta, full());  // the fixed entries keep hold_fixed's values
  else
    full() = theta;
  if (model_) {  // X = g(F; A) here, before the ranks are told to evaluate
    model_->set_full_params(packed_);
    theta_ = model_->latent_layout();
    require_finite(theta_, "entry", "the back-constraints' X (column-major) and the terms' parameters");
  }
  world_.broadcast(grad ? kValueAndGradient : kValue);
  const double value = evaluate_share(grad != nullptr);
  if (grad) {
    const Eigen::VectorXd g = model_ ? model_->packed_gradient(grad_) : grad_;
    *grad = fixed_ ? fixed_->gather(g) : g;
  }
  return value;
}

void DistributedObjective::serve() {
  if (world_.root()) throw Error("DistributedObjective::serve: rank 0 drives the evaluations");
  for (;;) {
    const std::int64_t command = world_.broadcast(std::int64_t{0});
    if (command == kFinish) return;
    evaluate_share(command == kValueAndGradient);
  }
}

void DistributedObjective::finish() {
  if (world_.root()) world_.broadcast(static_cast<std::int64_t>(kFinish));
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

std::vector<DistributedObjective::Timing> DistributedObjective::gather_timings() const {
  Eigen::MatrixXd mine(1, 4);
  mine << static_cast<double>(timing_.evaluations), timing_.share_wall, timing_.share_cpu, timing_.communication_wall;
  const Eigen::MatrixXd all = world_.gather_rows(mine);
  std::vector<Timing> t;
  for (Eigen::Index r = 0; r < all.rows(); ++r)
    t.push_back({static_cast<long>(all(r, 0)), all(r, 1), all(r, 2), all(r, 3)});
  return t;
}

double DistributedObjective::evaluate_share(bool with_gradient) {
  ++evaluations_;
  ++timing_.evaluations;
  auto t0 = Clock::now();
  world_.broadcast(theta_.data(), static_cast<std::size_t>(theta_.size()));
  timing_.communication_wall += seconds_since(t0);
  std::string failure;
  double value = 0;
  t0 = Clock::now();
  const double cpu0 = cpu_seconds();
  try {
    value = share_.evaluate(theta_, with_gradient ? &grad_ : nullptr);
  } catch (const NumericalError& e) {
    // Every rank reaches the sums below, so the ranks stay in step after a failure.
    failure = e.what();
    for (char& c : failure)
      if (c == '\n') c = ' ';  // one line per rank in the gathered messages
  } catch (const std::exception& e) {
    world_.abort(e.what());
  }
  timing_.share_wall += seconds_since(t0);  // includes the row share's sum, a small part
  timing_.share_cpu += cpu_seconds() - cpu0;
  if (with_gradient && !failure.empty()) grad_.setZero(theta_.size());
  double head[2] = {failure.empty() ? value : 0.0, failure.empty() ? 0.0 : 1.0};
  t0 = Clock::now();
  world_.sum(head, 2);
  if (with_gradient) world_.sum_to_root(grad_.data(), static_cast<std::size_t>(grad_.size()));
  timing_.communication_wall += seconds_since(t0);
  if (head[1] == 0) return head[0];
  // Only after a failure: every rank's message reaches rank 0. A row share's failure
  // is the same message on every rank (mpi_world.h): said once.
  const auto messages = world_.gather_strings({failure});
  if (!world_.root()) return 0;
  std::vector<std::string> distinct;
  std::string text;
  for (std::size_t r = 0; r < messages.size(); ++r)
    if (!messages[r].empty() && std::find(distinct.begin(), distinct.end(), messages[r]) == distinct.end()) {
      distinct.push_back(messages[r]);
      text += (text.empty() ? "" : "; ") + ("rank " + std::to_string(r) + ": " + messages[r]);
    }
  throw NumericalError(distinct.size() == 1 && messages[0] == distinct[0] ? distinct[0] : text);
}

}  // namespace tclvm::parallel
