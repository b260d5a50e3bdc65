#include "priors/locally_linear.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/error.h"

namespace tclvm::priors {

SparseMatrix locally_linear_weights(const Eigen::MatrixXd& F, const LocallyLinearOptions& o) {
  const Index N = F.rows();
  if (N < 2) throw Error("locally linear weights: need at least 2 points, got " + std::to_string(N));
  if (!F.allFinite()) throw Error("locally linear weights: features contain NaN or Inf");
  if (o.neighbours < 1 || o.neighbours >= N)
    throw Error("locally linear weights: K = " + std::to_string(o.neighbours) + " neighbours must be in [1, N-1 = " +
                std::to_string(N - 1) + "]");
  if (!(o.regularisation > 0)) throw Error("locally linear weights: regularisation must be > 0");
  if (!o.frame_index.empty() && static_cast<Index>(o.frame_index.size()) != N)
    throw Error("locally linear weights: frame_index has " + std::to_string(o.frame_index.size()) +
                " entries for " + std::to_string(N) + " points");
  // Which transition set each point is in (-1: none).
  std::vector<int> set_of(N, -1);
  for (std::size_t s = 0; s < o.transition_sets.size(); ++s)
    for (Index i : o.transition_sets[s]) {
      if (i < 0 || i >= N) throw Error("locally linear weights: transition point " + std::to_string(i) + " outside [0, N)");
      set_of[i] = static_cast<int>(s);
    }
  auto t = [&](Index i) { return o.frame_index.empty() ? double(i) : double(o.frame_index[i]); };

  const Eigen::VectorXd sq = F.rowwise().squaredNorm();
  const Index K = o.neighbours;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(N * K);
  std::vector<Index> order(N);
  Eigen::VectorXd dist(N);
  for (Index i = 0; i < N; ++i) {
    dist = (sq.array() + sq[i]).matrix() - 2.0 * (F * F.row(i).transpose());
    dist = dist.cwiseMax(0.0);
    if (set_of[i] >= 0)
      for (Index j = 0; j < N; ++j)
        if (set_of[j] == set_of[i]) dist[j] *= 1.0 - std::exp(-o.zeta * (t(i) - t(j)) * (t(i) - t(j)));
    dist[i] = INFINITY;
    std::iota(order.begin(), order.end(), 0);
    // Ties (repeated poses, zero distances of transition partners) break by index, so the
    // weights do not depend on the sort's whims.
    std::partial_sort(order.begin(), order.begin() + K, order.end(), [&](Index a, Index b) {
      return dist[a] < dist[b] || (dist[a] == dist[b] && a < b);
    });
    // A transition point is reconstructed from its set partners alone, with eq. 7's local
    // covariance 1 - exp(-zeta (t_j - t_k)^2) between them instead of the features': a
    // zero block at zeta = 0, so (regularised) they weigh alike whatever their poses and a
    // walk's contact is pulled towards the runs' contacts as much as towards the walks'.
    // (With the features' covariance the most similar poses, the walks', took the weight
    // and the constraint hardly moved anything; mixing in non-partners, whose eq. 7
    // covariance is 1, makes the local system indefinite.)
    Index k_used = K;
    if (set_of[i] >= 0) {
      k_used = 0;
      while (k_used < K && set_of[order[k_used]] == set_of[i]) ++k_used;
    }
    const bool transition = k_used > 0 && set_of[i] >= 0;
    if (!transition) k_used = K;  // no partner among the neighbours: the features decide
    Eigen::MatrixXd C(k_used, k_used);
    if (transition) {
      for (Index j = 0; j < k_used; ++j)
        for (Index k = 0; k < k_used; ++k) {
          const double dt = t(order[j]) - t(order[k]);
          C(j, k) = 1.0 - std::exp(-o.zeta * dt * dt);
        }
    } else {
      Eigen::MatrixXd Dif(K, F.cols());
      for (Index k = 0; k < K; ++k) Dif.row(k) = F.row(i) - F.row(order[k]);
      C = Dif * Dif.transpose();  // eq. 4's C_kj
    }
    const double tr = C.trace();
    C.diagonal().array() += o.regularisation * (tr > 0 ? tr : 1.0);
    Eigen::VectorXd w = C.ldlt().solve(Eigen::VectorXd::Ones(k_used));
    const double total = w.sum();
    if (!std::isfinite(total) || std::abs(total) < 1e-300)
      throw Error("locally linear weights: the local system of point " + std::to_string(i) + " is singular");
    w /= total;  // rescaled so that sum_j w_ij = 1
    for (Index k = 0; k < k_used; ++k) triplets.emplace_back(i, order[k], w[k]);
  }
  SparseMatrix W(N, N);
  W.setFromTriplets(triplets.begin(), triplets.end());
  return W;
}

LocallyLinearPrior::LocallyLinearPrior(std::vector<int> dims, std::vector<SparseMatrix> weights, double sigma2)
    : dims_(std::move(dims)), weights_(std::move(weights)), sigma2_(sigma2) {
  if (dims_.size() != weights_.size())
    throw Error("locally linear prior: " + std::to_string(dims_.size()) + " dimensions but " +
                std::to_string(weights_.size()) + " weight matrices");
  if (!(sigma2_ > 0)) throw Error("locally linear prior: sigma^2 must be > 0, got " + std::to_string(sigma2_));
  for (const auto& W : weights_) {
    if (W.rows() != W.cols() || W.rows() != weights_.front().rows())
      throw Error("locally linear prior: weight matrices must all be N x N");
    SparseMatrix I(W.rows(), W.cols());
    I.setIdentity();
    residual_.push_back(I - W);
  }
}

double LocallyLinearPrior::evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) const {
  double value = 0;
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    const int d = dims_[k];
    if (d < 0 || d >= X.cols() || X.rows() != residual_[k].rows())
      throw Error("locally linear prior: latent matrix is " + std::to_string(X.rows()) + "x" +
                  std::to_string(X.cols()) + ", the prior is on dimension " + std::to_string(d) +
                  " of " + std::to_string(residual_[k].rows()) + " points");
    const Eigen::VectorXd r = residual_[k] * X.col(d);
    value += r.squaredNorm() / sigma2_;
    if (dX) dX->col(d) += (2.0 / sigma2_) * (residual_[k].transpose() * r);
  }
  return value;
}

}  // namespace tclvm::priors
