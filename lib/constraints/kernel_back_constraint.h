#pragma once
// The kernel-regression back-constraint (section 6.1):
//   x_ij = sum_m a_jm k(f_i, f_m) + b_j,
// with a similarity k on per-point features f whose hyperparameters are fixed (following
// Lawrence & Quinonero-Candela): an RBF on the normalised poses, the periodic similarity
// on the phase, the transition similarity (eq. 6) on the frame index, or sums and
// products of them ("OR" and "AND" of similarities), or the transitions replacing the
// others at the transition frames.
#include "constraints/back_constraint.h"
#include "covariance/covariance.h"

namespace tclvm::constraints {

// One similarity on its own per-point features. Several of them add up ("OR" of
// similarities on different features, section 6.1): e.g. the periodic similarity on the
// phase plus the transition similarity (eq. 6) on the frame index, which a covariance on
// one feature matrix cannot express.
struct SimilarityTerm {
  Eigen::MatrixXd features;                          // N x p_t
  std::unique_ptr<covariance::Covariance> similarity;  // on p_t-dimensional inputs
};

class KernelBackConstraint : public BackConstraint {
 public:
  // features: N x p; similarity: a covariance on p-dimensional inputs (its square block,
  // white noise excluded, is the N x N similarity matrix, computed once on the host).
  KernelBackConstraint(std::vector<int> dims, Eigen::MatrixXd features,
                       std::unique_ptr<covariance::Covariance> similarity);
  // How the terms' similarities combine. Sum: K = sum_t K_t ("OR", section 6.1).
  // TransitionsReplace: one term is the transition similarity (eq. 6) and it replaces the
  // others at its transition frames: K(i, j) = g_i g_j sum_{t != tr} K_t(i, j) + K_tr(i, j),
  // g = TransitionSimilarity::gate of the frame index (0 at a transition frame). Added, eq. 6
  // is one common offset for every transition frame of a set (K_tr = Phi Phi^T, a column per
  // set): it moves a walk's contacts and a run's together and leaves their distance as the
  // other similarities put it. Replacing, it maps every frame of a set to one latent point,
  // and the frames near it part of the way (an "AND" of the others with "not a transition
  // frame", "OR" the transitions).
  enum class Combination { Sum, TransitionsReplace };
  // The terms' similarity matrices combined (at least one term, all with N rows).
  KernelBackConstraint(std::vector<int> dims, std::vector<SimilarityTerm> terms,
                       Combination combination = Combination::Sum);
  KernelBackConstraint(const KernelBackConstraint& other);

  std::unique_ptr<BackConstraint> clone() const override;
  std::string name() const override;
  Index num_points() const override { return F_.rows(); }
  Index num_params() const override { return A_.size() + b_.size(); }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  // Ridge regression of X0(:, dims) on the similarity matrix (ridge 1e-6 of its mean
  // diagonal, because a smooth similarity matrix is numerically singular; 1e-3 where the
  // transitions replace the others, kernel_back_constraint.cpp says why).
  void fit(const Eigen::MatrixXd& X0) override;
  // features: the terms' feature columns side by side, in term order.
  Eigen::MatrixXd map_new(const Eigen::MatrixXd& features) const override;

  const Eigen::MatrixXd& similarity_matrix() const { return K_; }
  // The first term's features and similarity (the only ones of a one-term mapping).
  const Eigen::MatrixXd& features() const { return F_; }
  const covariance::Covariance& similarity() const { return *similarity_; }
  // Term t (0: the first) of the sum.
  Index num_terms() const { return 1 + static_cast<Index>(extra_.size()); }
  const Eigen::MatrixXd& term_features(Index t) const;
  const covariance::Covariance& term_similarity(Index t) const;
  Combination combination() const { return combination_; }

 protected:
  Eigen::MatrixXd do_map() const override;
  void do_gradient(const Eigen::MatrixXd& G, Eigen::Ref<Eigen::VectorXd> dparams) const override;

 private:
  void check_term(const Eigen::MatrixXd& F, const covariance::Covariance* k, Index t) const;
  // The combined similarity of points whose features for term t are rows[t] to the training
  // points (N columns).
  Eigen::MatrixXd similarity_to_training(const std::vector<Eigen::MatrixXd>& rows) const;
  Eigen::MatrixXd F_;
  std::unique_ptr<covariance::Covariance> similarity_;
  std::vector<SimilarityTerm> extra_;  // terms 1.. of the sum
  Combination combination_ = Combination::Sum;
  Index transition_term_ = -1;  // TransitionsReplace: the transition similarity's term
  Eigen::MatrixXd K_;  // N x N, fixed
  Eigen::MatrixXd A_;  // N x k
  Eigen::VectorXd b_;  // k
};

}  // namespace tclvm::constraints
