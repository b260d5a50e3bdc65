#include "constraints/back_constraint.h"

#include <algorithm>

#include "util/error.h"

namespace tclvm::constraints {

BackConstraintSet::BackConstraintSet(const BackConstraintSet& other) { *this = other; }

BackConstraintSet& BackConstraintSet::operator=(const BackConstraintSet& other) {
  if (this == &other) return *this;
  mappings_.clear();
  for (const auto& m : other.mappings_) mappings_.push_back(m->clone());
  return *this;
}

void BackConstraintSet::add(std::unique_ptr<BackConstraint> mapping) {
  for (const auto& m : mappings_) {
    if (m->num_points() != mapping->num_points())
      throw Error("back-constraint " + mapping->name() + " maps " +
                  std::to_string(mapping->num_points()) + " points, but " + m->name() + " maps " +
                  std::to_string(m->num_points()));
    for (int d : mapping->dims())
      if (std::find(m->dims().begin(), m->dims().end(), d) != m->dims().end())
        throw Error("latent dimension " + std::to_string(d) + " is constrained by both " +
                    m->name() + " and " + mapping->name());
  }
  mappings_.push_back(std::move(mapping));
}

std::vector<int> BackConstraintSet::free_dims(int q) const {
  std::vector<int> free;
  for (int d = 0; d < q; ++d) {
    bool taken = false;
    for (const auto& m : mappings_)
      taken |= std::find(m->dims().begin(), m->dims().end(), d) != m->dims().end();
    if (!taken) free.push_back(d);
  }
  return free;
}

Index BackConstraintSet::num_params() const {
  Index n = 0;
  for (const auto& m : mappings_) n += m->num_params();
  return n;
}

Eigen::VectorXd BackConstraintSet::params() const {
  Eigen::VectorXd p(num_params());
  Index at = 0;
  for (const auto& m : mappings_) {
    p.segment(at, m->num_params()) = m->params();
    at += m->num_params();
  }
  return p;
}

void BackConstraintSet::set_params(const Eigen::VectorXd& p) {
  if (p.size() != num_params())
    throw Error("back-constraint parameters: expected " + std::to_string(num_params()) +
                " values, got " + std::to_string(p.size()));
  Index at = 0;
  for (auto& m : mappings_) {
    m->set_params(p.segment(at, m->num_params()));
    at += m->num_params();
  }
}

std::vector<std::string> BackConstraintSet::param_names() const {
  std::vector<std::string> names;
  for (const auto& m : mappings_) {
    auto n = m->param_names();
    names.insert(names.end(), n.begin(), n.end());
  }
  return names;
}

void BackConstraintSet::map(Eigen::MatrixXd& X) const {
  for (const auto& m : mappings_) m->map(X);
}

void BackConstraintSet::gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  Index at = 0;
  for (const auto& m : mappings_) {
    m->gradient(dX, dparams.segment(at, m->num_params()));
    at += m->num_params();
  }
}

void BackConstraintSet::fit(const Eigen::MatrixXd& X0) {
  for (auto& m : mappings_) m->fit(X0);
}

}  // namespace tclvm::constraints
