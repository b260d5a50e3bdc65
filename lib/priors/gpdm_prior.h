#pragma once
// The GPDM dynamics prior (eq. 3 and footnote 2), one dynamics GP per activity (section
// 6.4: a block-diagonal dynamics kernel), never across sequence boundaries:
//   -log p(X) = sum_seq -log N(x_start | 0, s0^2 I)
//             + sum_activity -log N(X_out | 0, K_X(X_in))   [+ sum_i ln alpha_i, eq. 5]
// where each activity's rows pair x[t] (inputs) with x[t+1] or, as the authors' toolbox
// did for Table 1, x[t+1] - x[t] (outputs) within each of its sequences.
//
// Each activity's dynamics is a GpMapping (the same FITC / full GP code as the pose
// mapping) whose inputs and outputs are both latent points: its gradients with respect to
// inputs, outputs and tied inducing inputs are scattered back onto the rows of X.
// An objective term of the model (namespace tclvm::model, built into tclvm_model), kept
// in lib/priors/ beside the other priors on X.
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "model/fixed_parameters.h"
#include "model/gp_mapping.h"
#include "model/objective_term.h"

namespace tclvm::model {

// A training sequence: rows [start, start + length) of X, with its activity label.
struct Sequence {
  Index start = 0;
  Index length = 0;
  std::string activity;
};

struct DynamicsConfig {
  Approximation approx = Approximation::Fitc;
  Index inducing = 100;          // per activity (capped at its number of pairs)
  bool tie_inducing = true;      // Z = X_in[round(linspace(1, n, M))], or free Z
  bool difference = true;        // outputs x[t+1] - x[t] (else x[t+1])
  std::string kernel = "sum(rbf,white)";
  // The protocol's initial values.
  double inverse_width = 0.2;
  double rbf_variance = 0.01;
  double white_variance = 0.95;
  bool learn_hyperparameters = true;
  bool hyperprior = true;        // eq. 5 on the dynamics hyperparameters
  // The white kernel is the dynamics noise; beta only adds a negligible, fixed 1/beta.
  double beta = 1e6;
  double start_variance = 1.0;   // s0^2 of each sequence's first point
};

class GpdmPrior final : public ObjectiveTerm {
 public:
  GpdmPrior(compute::Backend& backend, const DynamicsConfig& config, std::vector<Sequence> sequences,
            const Eigen::MatrixXd& X);

  std::string name() const override { return "dynamics"; }
  std::string kind() const override { return "gpdm"; }
  Index num_params() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  double evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                  Eigen::Ref<Eigen::VectorXd> dparams) override;
  // One task per activity: its GP's likelihood and gradients (none when the GPs' rows are
  // split across processes: their sums are collective calls).
  void prepare(const Eigen::MatrixXd& X, bool with_gradient, std::vector<std::function<void()>>& tasks) override;
  void discard_prepared() override { prepared_.drop(); }
  void save(Archive& archive) const override;
  static std::unique_ptr<GpdmPrior> load(compute::Backend& backend, const Archive& a,
                                         const Eigen::MatrixXd& X);

  const DynamicsConfig& config() const { return config_; }
  const std::vector<Sequence>& sequences() const { return sequences_; }
  std::vector<std::string> activities() const;
  // The dynamics GP of one activity and its (input, output) row pairs of X.
  GpMapping& activity_mapping(const std::string& activity);
  const std::vector<std::pair<Index, Index>>& activity_pairs(const std::string& activity) const;
  // Which of that GP's parameters the prior optimises (its num_free() entries of params()).
  const FixedParameters& activity_held(const std::string& activity) const { return find(activity).held; }

  // Mean of the next latent point given x[t] under one activity's dynamics (n x q inputs;
  // the difference model adds x[t] back), and the predictive variance per point.
  void predict_next(const std::string& activity, const Eigen::MatrixXd& X,
                    const Eigen::MatrixXd& Xt, Eigen::MatrixXd& mean, Eigen::VectorXd& variance);
  // The closed-form posterior of one activity's dynamics GP (GpMapping::posterior) at the
  // current parameters and latent positions X: inputs x[t], outputs x[t+1] (or x[t+1] - x[t]
  // when config().difference), for reconstruction under the learned dynamics.
  void posterior(const std::string& activity, const Eigen::MatrixXd& X, Eigen::MatrixXd& U,
                 Eigen::MatrixXd& W, Eigen::MatrixXd& Q);

 private:
  struct Activity {
    std::string name;
    std::vector<std::pair<Index, Index>> pairs;  // (row of x[t], row of x[t+1])
    std::unique_ptr<GpMapping> gp;
    // The gp's parameters the prior holds out of the optimiser: beta always, the kernel's
    // hyperparameters without learn_hyperparameters (free inducing inputs always move).
    FixedParameters held;
    Eigen::MatrixXd Xin, Xout, dXin;
    double value = 0;          // the gp's value and full gradient of the last compute
    Eigen::VectorXd dfull;
  };
  void compute(Activity& a, const Eigen::MatrixXd& X, bool with_gradient);  // evaluate()'s costly part
  Activity& find(const std::string& activity);
  const Activity& find(const std::string& activity) const;
  void gather(const Activity& a, const Eigen::MatrixXd& X, Eigen::MatrixXd& Xin, Eigen::MatrixXd& Xout) const;

  DynamicsConfig config_;
  std::vector<Sequence> sequences_;
  std::vector<Activity> activities_;
  PreparedEvaluation prepared_;  // prepare()'s promise, kept by the next evaluate()
};

// Sequences from consecutive blocks: lengths and activity labels in row order.
std::vector<Sequence> make_sequences(const std::vector<Index>& lengths,
                                     const std::vector<std::string>& activities);

// The pieces of eq. 3 that GpdmPrior and a share of it on one MPI rank (lib/parallel) both
// evaluate, each in one place.
//
// Each activity's (row of x[t], row of x[t+1]) pairs within its sequences, activities in
// the order they first appear; one whose sequences are all single frames has no entry.
struct ActivityPairs {
  std::string name;
  std::vector<std::pair<Index, Index>> pairs;
};
std::vector<ActivityPairs> activity_pairs(const std::vector<Sequence>& sequences);
// The dynamics GP's inputs x[t] and outputs x[t+1] (x[t+1] - x[t] when difference) of pairs.
void gather_pairs(const std::vector<std::pair<Index, Index>>& pairs, const Eigen::MatrixXd& X, bool difference,
                  Eigen::MatrixXd& Xin, Eigen::MatrixXd& Xout);
// dL/dX from the gradients with respect to those inputs and outputs, accumulated into dX.
void scatter_pair_gradient(const std::vector<std::pair<Index, Index>>& pairs, const Eigen::MatrixXd& dXin,
                           const Eigen::MatrixXd& dXout, bool difference, Eigen::MatrixXd& dX);
// sum over sequences of -log N(x_start | 0, s0^2 I); its gradient accumulated into dX when non-null.
double start_points(const std::vector<Sequence>& sequences, const Eigen::MatrixXd& X, double start_variance,
                    Eigen::MatrixXd* dX);

}  // namespace tclvm::model
