#pragma once
// Back-constraints (section 5 of the paper, after Lawrence & Quinonero-Candela 2006):
// some latent dimensions of the training points are not free parameters but a smooth
// function of per-point features, X(:, dims) = g(F; A). The optimiser then moves A, and
// dL/dA follows from dL/dX by the chain rule.
//
// Features F are whatever the similarity is defined on: the normalised poses Y for the
// pose kernel and the MLP, the phase for the periodic topology, the frame index for the
// transition similarity (eq. 6).
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace tclvm::constraints {

using Eigen::Index;

class BackConstraint {
 public:
  virtual ~BackConstraint() = default;
  virtual std::unique_ptr<BackConstraint> clone() const = 0;
  // "rbf(width=...)", "mlp(H=10)", ...
  virtual std::string name() const = 0;
  // The latent dimensions this mapping sets, in the order of its outputs.
  const std::vector<int>& dims() const { return dims_; }
  // Number of training points it maps.
  virtual Index num_points() const = 0;

  virtual Index num_params() const = 0;
  virtual Eigen::VectorXd params() const = 0;
  virtual void set_params(const Eigen::VectorXd& params) = 0;
  virtual std::vector<std::string> param_names() const = 0;

  // Writes X(:, dims()) for the training points (X: num_points x q).
  void map(Eigen::MatrixXd& X) const;
  // Given dL/dX (num_points x q), accumulates (+=) dL/dparams (size num_params()).
  void gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> dparams) const;
  // Sets the parameters so that map() reproduces X0(:, dims()) as closely as the mapping
  // can (least squares): how a back-constrained model starts from a PCA initialisation.
  virtual void fit(const Eigen::MatrixXd& X0) = 0;
  // Latent coordinates (rows x dims().size()) of new points given their features, for
  // mappings whose features exist for a new pose; throws for the others.
  virtual Eigen::MatrixXd map_new(const Eigen::MatrixXd& features) const = 0;

 protected:
  explicit BackConstraint(std::vector<int> dims) : dims_(std::move(dims)) {}
  // What map and gradient ask of a mapping, once they have checked the shapes: the mapped
  // coordinates of the training points (num_points x dims().size()), and given
  // G = dL/d(those coordinates), dparams += dL/dparams.
  virtual Eigen::MatrixXd do_map() const = 0;
  virtual void do_gradient(const Eigen::MatrixXd& G, Eigen::Ref<Eigen::VectorXd> dparams) const = 0;
  std::vector<int> dims_;
};

// Several mappings on disjoint latent dimensions; the dimensions none of them sets stay
// free (section 6.3: back-constraints on some dimensions, priors or nothing on others).
class BackConstraintSet {
 public:
  BackConstraintSet() = default;
  BackConstraintSet(const BackConstraintSet& other);
  BackConstraintSet& operator=(const BackConstraintSet& other);
  BackConstraintSet(BackConstraintSet&&) = default;
  BackConstraintSet& operator=(BackConstraintSet&&) = default;

  // Throws when a dimension is already constrained or the point counts differ.
  void add(std::unique_ptr<BackConstraint> mapping);
  bool empty() const { return mappings_.empty(); }
  const std::vector<std::unique_ptr<BackConstraint>>& mappings() const { return mappings_; }
  // Latent dimensions (of q) that no mapping sets.
  std::vector<int> free_dims(int q) const;

  Index num_params() const;
  Eigen::VectorXd params() const;
  void set_params(const Eigen::VectorXd& params);
  std::vector<std::string> param_names() const;
  void map(Eigen::MatrixXd& X) const;
  void gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> dparams) const;
  void fit(const Eigen::MatrixXd& X0);

 private:
  std::vector<std::unique_ptr<BackConstraint>> mappings_;
};

}  // namespace tclvm::constraints
