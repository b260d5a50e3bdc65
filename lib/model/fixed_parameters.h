#pragma once
// Which of a model's parameters are fixed (held at their value while the rest are
// optimised), by name: "mapping.log white.variance", "dynamics.walk.*", "X[*,2]". The
// optimiser sees only the free ones; packing the free entries out of the full vector and
// back is done here, once, for every component: the model's --fix, and the parameters of
// each GPDM dynamics GP that the prior never optimises (its beta; its hyperparameters under
// --fixed-dynamics).
#include <Eigen/Dense>
#include <set>
#include <string>
#include <vector>

namespace tclvm::model {

// Exact name, or a glob: '*' any run of characters (dots included), '?' one character.
bool name_matches(const std::string& pattern, const std::string& name);

class FixedParameters {
 public:
  // Fixes every name that matches `pattern` among `names` (the model's full list), as
  // written or without its "log " ("mapping.white.variance" for "mapping.log white.variance"). Throws,
  // listing the names, when nothing matches: a misspelt name must not pass unseen.
  void fix(const std::string& pattern, const std::vector<std::string>& names);
  // The fixed names, in the order they were fixed (what a model file records).
  const std::vector<std::string>& names() const { return fixed_; }
  bool empty() const { return fixed_.empty(); }

  // Recomputes which entries of the full vector are free, after fix() or a change of the
  // model's structure (back-constraints, terms). Throws when a fixed name is gone.
  void index(const std::vector<std::string>& names);
  Eigen::Index num_free() const { return static_cast<Eigen::Index>(free_.size()); }
  // The free entries' names, of `names` (the full list given to index()).
  std::vector<std::string> free_names(const std::vector<std::string>& names) const;
  // full -> free entries, and free entries written back into full.
  Eigen::VectorXd gather(const Eigen::VectorXd& full) const;
  void scatter(const Eigen::VectorXd& free, Eigen::VectorXd& full) const;

 private:
  std::vector<std::string> fixed_;
  std::set<std::string> fixed_set_;
  std::vector<Eigen::Index> free_;  // indices into the full vector
};

}  // namespace tclvm::model
