#include "constraints/back_constraint.h"

#include <algorithm>

#include "util/error.h"
#include "util/parameters.h"

namespace tclvm::constraints {

void BackConstraint::map(Eigen::MatrixXd& X) const {
  if (X.rows() != num_points())
    throw Error(name() + ": latent matrix has " + std::to_string(X.rows()) + " rows, mapping has " +
                std::to_string(num_points()) + " points");
  const Eigen::MatrixXd out = do_map();
  for (std::size_t j = 0; j < dims_.size(); ++j) X.col(dims_[j]) = out.col(j);
}

void BackConstraint::gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  if (dparams.size() != num_params())
    throw Error(name() + ": gradient buffer has " + std::to_string(dparams.size()) +
                " entries, expected " + std::to_string(num_params()));
  Eigen::MatrixXd G(num_points(), static_cast<Index>(dims_.size()));
  for (std::size_t j = 0; j < dims_.size(); ++j) G.col(j) = dX.col(dims_[j]);
  do_gradient(G, dparams);
}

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

Index BackConstraintSet::num_params() const { return total_params(mappings_); }

Eigen::VectorXd BackConstraintSet::params() const { return concatenated_params(mappings_); }

void BackConstraintSet::set_params(const Eigen::VectorXd& p) {
  check_param_count("back-constraints", p, num_params());
  Index at = 0;
  for (auto& m : mappings_) {
    m->set_params(p.segment(at, m->num_params()));
    at += m->num_params();
  }
}

std::vector<std::string> BackConstraintSet::param_names() const { return concatenated_names(mappings_); }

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
