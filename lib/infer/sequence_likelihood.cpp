#include "infer/sequence_likelihood.h"

#include <cmath>
#include <map>
#include <vector>

#include "likelihood/jitter_cholesky.h"
#include "util/error.h"

namespace tclvm::infer {

double joint_gaussian_negative_log_likelihood(const Eigen::MatrixXd& C, double noise, const Eigen::MatrixXd& R,
                                              const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>& present,
                                              Eigen::MatrixXd* dR, Eigen::MatrixXd* dC, const std::string& what) {
  const Index T = R.rows(), D = R.cols();
  if (C.rows() != T || C.cols() != T || present.rows() != T || present.cols() != D)
    throw Error(what + ": covariance " + std::to_string(C.rows()) + "x" + std::to_string(C.cols()) + ", residuals " +
                std::to_string(T) + "x" + std::to_string(D) + ", mask " + std::to_string(present.rows()) + "x" +
                std::to_string(present.cols()));
  if (!(noise >= 0)) throw Error(what + ": noise variance must be >= 0, got " + std::to_string(noise));
  // Columns grouped by the rows they have: one factorisation per pattern (the protocol's
  // task has two, complete columns and columns removed from a frame on).
  std::map<std::vector<bool>, std::vector<Index>> groups;
  for (Index d = 0; d < D; ++d) {
    std::vector<bool> rows(T);
    for (Index t = 0; t < T; ++t) rows[t] = present(t, d);
    groups[rows].push_back(d);
  }
  double value = 0;
  for (const auto& [rows, cols] : groups) {
    std::vector<Index> idx;
    for (Index t = 0; t < T; ++t)
      if (rows[t]) idx.push_back(t);
    const Index n = static_cast<Index>(idx.size()), k = static_cast<Index>(cols.size());
    if (n == 0) continue;
    Eigen::MatrixXd S = C(idx, idx);
    S.diagonal().array() += noise;
    double jitter = 0;
    Eigen::MatrixXd L;
    likelihood::jitter_cholesky(S, jitter, L, what + " covariance of " + std::to_string(n) + " points");
    const auto solve = [&](const Eigen::MatrixXd& B) {  // S^-1 B = L^-T L^-1 B
      return Eigen::MatrixXd(L.triangularView<Eigen::Lower>().adjoint().solve(L.triangularView<Eigen::Lower>().solve(B)));
    };
    const Eigen::MatrixXd Rg = R(idx, cols);
    const Eigen::MatrixXd alpha = solve(Rg);  // S^-1 R, n x k
    const double logdet = 2 * L.diagonal().array().log().sum();
    value += 0.5 * Rg.cwiseProduct(alpha).sum() + 0.5 * k * (logdet + n * std::log(2 * M_PI));
    if (dR) (*dR)(idx, cols) += alpha;
    if (dC) {
      const Eigen::MatrixXd Sinv = solve(Eigen::MatrixXd::Identity(n, n));
      (*dC)(idx, idx) += 0.5 * (k * Sinv - alpha * alpha.transpose());
    }
  }
  return value;
}

double sequence_negative_log_likelihood(const Predictive& mapping, double noise, const Eigen::MatrixXd& X,
                                        const Eigen::MatrixXd& Y, const Observed& observed, Eigen::MatrixXd* dX) {
  const Index T = X.rows();
  if (Y.rows() != T || observed.rows() != T || observed.mask.cols() != Y.cols() || Y.cols() != mapping.output_dim())
    throw Error("sequence likelihood: X has " + std::to_string(T) + " rows, Y is " + std::to_string(Y.rows()) + "x" +
                std::to_string(Y.cols()) + ", the mask " + std::to_string(observed.rows()) + "x" +
                std::to_string(observed.mask.cols()) + " and the mapping has " +
                std::to_string(mapping.output_dim()) + " outputs");
  Eigen::MatrixXd mean, C;
  mapping.predict_joint(X, mean, C);
  const Eigen::MatrixXd R = (Y - mean).cwiseProduct(observed.mask.cast<double>());
  Eigen::MatrixXd dR = Eigen::MatrixXd::Zero(T, Y.cols()), dC = Eigen::MatrixXd::Zero(T, T);
  const double value = joint_gaussian_negative_log_likelihood(C, noise, R, observed.mask, dX ? &dR : nullptr,
                                                              dX ? &dC : nullptr, "sequence likelihood");
  if (dX) *dX += mapping.joint_gradient(X, -dR, dC);
  return value;
}

double dynamics_sequence_negative_log_likelihood(const DynamicsPredictive& dyn, const Eigen::MatrixXd& X,
                                                 Eigen::MatrixXd* dX) {
  if (!dyn.dynamics) throw Error("dynamics sequence likelihood: no dynamics model given");
  const Index T = X.rows(), q = X.cols();
  if (T < 2) return 0;
  if (dyn.dynamics->latent_dim() != q || dyn.dynamics->output_dim() != q)
    throw Error("dynamics sequence likelihood: the dynamics maps " + std::to_string(dyn.dynamics->latent_dim()) +
                " to " + std::to_string(dyn.dynamics->output_dim()) + " dimensions, the trajectory has " +
                std::to_string(q));
  const Eigen::MatrixXd Xin = X.topRows(T - 1);
  Eigen::MatrixXd target = X.bottomRows(T - 1);
  if (dyn.difference) target -= Xin;
  Eigen::MatrixXd mean, C;
  dyn.dynamics->predict_joint(Xin, mean, C);
  const Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> all =
      Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(T - 1, q, true);
  Eigen::MatrixXd dR = Eigen::MatrixXd::Zero(T - 1, q), dC = Eigen::MatrixXd::Zero(T - 1, T - 1);
  const double value = joint_gaussian_negative_log_likelihood(C, dyn.noise_variance, target - mean, all,
                                                              dX ? &dR : nullptr, dX ? &dC : nullptr,
                                                              "dynamics sequence likelihood");
  if (dX) {
    dX->bottomRows(T - 1) += dR;
    if (dyn.difference) dX->topRows(T - 1) -= dR;
    dX->topRows(T - 1) += dyn.dynamics->joint_gradient(Xin, -dR, dC);
  }
  return value;
}

}  // namespace tclvm::infer
