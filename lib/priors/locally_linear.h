#pragma once
// The locally linear prior of the LL-GPLVM (section 5.1, eqs. 4-5), generalised per
// latent dimension (section 6.2):
//   -log p(X | w) = (1/sigma^2) sum_d sum_i (x_id - sum_j w^d_ij x_jd)^2 + const,
// where each latent dimension d has its own neighbourhoods and weights, computed from its
// own features: the poses for the usual Euclidean LLE, cos(phase) and sin(phase) for the
// cylindrical topology (eqs. 8-9). Transition sets (eq. 7) change which points are
// neighbours, so that points where transitions are possible are reconstructed from each
// other and pulled together.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

namespace tclvm::priors {

using Eigen::Index;
using SparseMatrix = Eigen::SparseMatrix<double>;

struct LocallyLinearOptions {
  int neighbours = 8;           // K
  double regularisation = 1e-3; // local Gram += r * trace * I (needed when K > feature dim)
  // Transitions (eq. 7): pairs (i, j) in the same transition set have their neighbour
  // distance multiplied by 1 - exp(-zeta (t_i - t_j)^2), t the frame index: zeta = 0
  // makes same-set points each other's nearest neighbours.
  std::vector<std::vector<Index>> transition_sets;
  double zeta = 0;
  std::vector<Index> frame_index;  // t_i per point (empty: 0, 1, 2, ...)
};

// Row-stochastic reconstruction weights W (N x N, K non-zeros per row, each row summing
// to 1) from features F (N x p): eq. 4 on the neighbours of each point.
SparseMatrix locally_linear_weights(const Eigen::MatrixXd& F, const LocallyLinearOptions& options);

// The prior on some latent dimensions: dims[k] is reconstructed with weights[k].
class LocallyLinearPrior {
 public:
  LocallyLinearPrior(std::vector<int> dims, std::vector<SparseMatrix> weights, double sigma2);

  // Value (1/sigma^2) sum ||(I - W) x_d||^2 and, when dX is non-null, dX += its gradient.
  double evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) const;

  const std::vector<int>& dims() const { return dims_; }
  const std::vector<SparseMatrix>& weights() const { return weights_; }
  double sigma2() const { return sigma2_; }

 private:
  std::vector<int> dims_;
  std::vector<SparseMatrix> weights_;
  std::vector<SparseMatrix> residual_;  // I - W per dimension
  double sigma2_;
};

}  // namespace tclvm::priors
