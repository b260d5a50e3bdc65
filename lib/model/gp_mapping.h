#pragma once
// The GP mapping from latent space to poses as an objective term:
//   -log p(Y | X, Z, theta, beta) [+ the hyperparameter prior of eq. 5, sum_i ln theta_i
//   over the covariance's positive hyperparameters and beta, i.e. p(theta) ∝ prod 1/theta_i].
// Inducing inputs Z are free parameters, or tied to the latent positions of chosen training
// frames (Z = X[indices], the published runs: round(linspace(1, N, M))), in which case
// their gradient flows into dX and they are not parameters.
// Parameters (in order): Z (M x q column-major, free only), covariance log-parameters, log beta,
// then, with learned output scales, one log scale per output column.
//
// Learned output scales (GPmat's learnScales, beyond the paper): column j of the normalised
// outputs is modelled as y_j = y'_j / s_j with y' ~ the GP above, i.e. column j's whole
// covariance (signal and noise) is (K + I / beta) / s_j^2, so a column the latent space
// explains poorly is given a larger variance and weighs less in the fit and in
// reconstruction. -log p(Y) = -log p(Y diag(s)) - N sum_j log s_j; the scales are
// s = exp(a - mean(a)), geometric mean 1, because a common factor of all s_j is the kernel's
// own variance (and the eq. 5 hyperprior would drive it to zero): the Jacobian term is then
// zero and a's gradient has no mean component. (GPmat's learnScales leaves that factor free
// and adds -sum_j log scale_j once, not N times.)
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "likelihood/likelihood.h"
#include "likelihood/row_share.h"
#include "model/objective_term.h"
#include "model/options.h"

namespace tclvm::model {

struct GpMappingConfig {
  Approximation approx = Approximation::Fitc;
  std::string kernel = "sum(rbf,bias,white)";
  bool hyperprior = true;                      // eq. 5
  double beta = 1e3;                           // initial noise precision (the protocol's)
  bool learn_scales = false;                   // one learned scale per output column (above)
};

class GpMapping final : public ObjectiveTerm {
 public:
  // Z: initial inducing inputs (M x q; ignored for the exact GP); tied: the 0-based frames Z is
  // tied to (empty: free Z).
  GpMapping(compute::Backend& backend, const GpMappingConfig& config, const Eigen::MatrixXd& Y,
            Index q, Eigen::MatrixXd Z, std::vector<Index> tied);
  std::string name() const override { return "mapping"; }
  std::string kind() const override { return "gp_mapping"; }
  Index num_params() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  double evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                  Eigen::Ref<Eigen::VectorXd> dparams) override;
  // One task: the likelihood and its gradients (none under a row share, whose sums are
  // collective calls).
  void prepare(const Eigen::MatrixXd& X, bool with_gradient, std::vector<std::function<void()>>& tasks) override;
  void discard_prepared() override;
  // Waits for the work this thread queued on the mapping's backend (a task's last step).
  void finish_device_work() { backend_.finish(); }
  void save(Archive& archive) const override;
  static std::unique_ptr<GpMapping> load(compute::Backend& backend, const Archive& a,
                                         const Eigen::MatrixXd& Y, Index q);

  // Posterior mean (n x D, normalised units) and variance of f at new latent points, at the
  // current parameters and training positions X. With learned scales the variance is in the
  // scaled units: column j's is variance / s_j^2 (output_scales()).
  void predict(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean,
               Eigen::VectorXd& variance);

  // The closed-form posterior at the current parameters and training positions X:
  // mean(x) = k(x, U) W, var(x) = k(x, x) - k(x, U) Q k(U, x); U = Z (FITC) or X (full).
  // W gives the mean in normalised units; var is in the scaled units, as for predict().
  void posterior(const Eigen::MatrixXd& X, Eigen::MatrixXd& U, Eigen::MatrixXd& W, Eigen::MatrixXd& Q);

  // Replaces the outputs (same shape) and, after an evaluate() with gradients, gives
  // dL/dY: what the GPDM prior needs, whose outputs are latent points.
  void set_outputs(const Eigen::MatrixXd& Y);
  const Eigen::MatrixXd& output_gradient() const { return dYh_; }

  // s (1 x D): the learned output scales (above), ones without them.
  Eigen::RowVectorXd output_scales() const;
  // s = exp(a - mean(a)) of the parameters a (the model file's mapping.log_scales).
  static Eigen::RowVectorXd scales_of(const Eigen::VectorXd& log_scales);
  bool learns_scales() const { return config_.learn_scales; }

  // Makes this mapping one share of rows split across processes (likelihood/row_share.h):
  // FITC only; the hyperprior is then added by the share that adds the shared terms.
  void set_row_share(likelihood::RowShare* share);
  bool row_shared() const { return row_shared_; }

  const GpMappingConfig& config() const { return config_; }
  bool tied() const { return !tied_.empty(); }
  const std::vector<Index>& tied_indices() const { return tied_; }
  // Current inducing inputs (for tied ones: as of the last evaluate/predict).
  const Eigen::MatrixXd& Z() const { return Z_; }
  const covariance::Covariance& kernel() const { return *kernel_; }
  double log_beta() const { return log_beta_; }
  likelihood::Likelihood& likelihood() { return *lik_; }

 private:
  void upload(const Eigen::MatrixXd& X);
  void compute(const Eigen::MatrixXd& X, bool with_gradient);  // evaluate()'s costly part
  double accumulate(Eigen::MatrixXd* dX, Eigen::Ref<Eigen::VectorXd> dparams);  // and the rest
  void apply_scales();  // the likelihood's outputs Y0 diag(s) at the current scales
  compute::Backend& backend_;
  GpMappingConfig config_;
  Index N_, q_, M_;
  std::unique_ptr<covariance::Covariance> kernel_;
  // The log-parameters exactly as the optimiser set them: the covariance stores natural
  // values, and log(exp(a)) != a in the last bit would break exact resumption.
  Eigen::VectorXd kparams_;
  std::unique_ptr<likelihood::Likelihood> lik_;
  Eigen::MatrixXd Z_;
  std::vector<Index> tied_;
  double log_beta_;
  Eigen::MatrixXd Y0_;              // the outputs as given (normalised units)
  Eigen::VectorXd log_scales_;      // a (D; empty without learned scales), as the optimiser set it
  Eigen::RowVectorXd applied_scales_;  // the s the likelihood's outputs were last scaled by
  bool adds_hyperprior_ = true;  // false on all but one share of split rows
  bool row_shared_ = false;
  PreparedEvaluation prepared_;  // prepare()'s promise, kept by the next evaluate()
  double value_ = 0;                  // compute()'s results
  likelihood::LikelihoodGradient g_;
  compute::DeviceMatrix Xd_, Zd_, dXd_, dZd_;
  Eigen::MatrixXd dXh_, dZh_, dYh_;
};

// The frames round(linspace(1, N, M)) (1-based, as the published runs), returned 0-based.
std::vector<Index> default_inducing_frames(Index N, Index M);
// InducingPlacement::PerActivity: `activity` labels each of the N frames. M is split equally
// over the activities (in the order of their first frame; the first M mod A take one more;
// an activity with fewer frames than its share keeps them all and passes the rest on),
// and each activity's share is round(linspace) over its own frames in the data's order.
// Returned ascending, 0-based. On CMU-35's training set the 9 runs' 356 frames get 50 of
// 100 instead of 13.
std::vector<Index> per_activity_inducing_frames(const std::vector<std::string>& activity, Index M);

}  // namespace tclvm::model
