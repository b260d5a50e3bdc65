#pragma once
// The GP-LVM (eq. 2 with FITC, section 4): latent positions X, a GP mapping to the
// normalised poses Y, and the terms of the negative log posterior that add up to the
// objective. The packed parameter vector the optimiser moves is
//   [ X's free columns (N each) | back-constraint parameters | term 0's | term 1's | ... ],
// term 0 being the GP mapping. Further terms (dynamics, LLE) are added with add_term().
// Without back-constraints every column of X is free; a back-constrained column is
// X(:, d) = g(features; A) (section 5) and A is optimised instead.
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "constraints/back_constraint.h"
#include "model/archive.h"
#include "model/fixed_parameters.h"
#include "model/gp_mapping.h"
#include "model/objective_term.h"

namespace tclvm::model {

// What a model's rows are relative to the poses they came from, where a predicted sequence
// turns back into motion: World, the vectors as given (the missing-data protocol's pose59,
// or any data); Heading, pose59 in the body's heading frame (mocap/pose59_heading.h), so
// that trials going different ways share their steps; simulate_model turns those back.
enum class PoseFrame { World, Heading };
std::string to_string(PoseFrame f);            // "world", "heading"
PoseFrame parse_pose_frame(const std::string& s, const std::string& what);  // throws naming `what`

// Y_raw = Y / scale + bias per column (scale = 1 / standard deviation), as lib/data does.
struct Normalisation {
  Eigen::VectorXd bias, scale;  // D each
  PoseFrame pose_frame = PoseFrame::World;  // Heading needs D = 59
  // The rows are the pose vectors of BVH motion of this hierarchy (mocap/bvh_pose.h; BVH text
  // without frames, record 'data.bvh_hierarchy'), so that simulated motion is written on it;
  // empty for the 59-dim CMU vector and other data.
  std::string bvh_hierarchy;
};

struct ModelConfig {
  Index latent_dim = 3;
  Index inducing = 100;          // M (FITC)
  bool tie_inducing = true;      // Z = X[frames] (published); else free Z, starting there
  // How the frames were chosen (model/options.h); build_model fills `inducing_frames` for
  // PerActivity from the sequences' activities. Empty frames: round(linspace(1, N, M)).
  InducingPlacement inducing_placement = InducingPlacement::Spaced;
  std::vector<Index> inducing_frames;
  Initialisation init = Initialisation::Pca;
  unsigned seed = 1;             // random initialisation
  double x_prior_variance = 1.0; // Gaussian prior on X (0: no prior)
  GpMappingConfig mapping;
};

// Latent initialisation: PCA of Y scaled to unit variance per dimension (signs fixed so
// the largest loading is positive), or N(0, 1e-2) seeded.
Eigen::MatrixXd pca_latent(const Eigen::MatrixXd& Y, Index q);
Eigen::MatrixXd random_latent(Index N, Index q, unsigned seed);

class LatentVariableModel {
 public:
  LatentVariableModel(compute::Backend& backend, const ModelConfig& config, Eigen::MatrixXd Y,
                      Normalisation normalisation);

  // The parameters the optimiser moves: every one but the fixed (all of them when none is).
  Index num_params() const;
  Eigen::VectorXd params() const;
  void set_params(const Eigen::VectorXd& theta);
  std::vector<std::string> param_names() const;
  // The negative log posterior at theta (sets the model's parameters); grad resized.
  double objective(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  // Holds the parameters named by `pattern` (a name of the full list, e.g.
  // "dynamics.walk.log rbf.inverse_width", or a glob with * and ?) at their current value:
  // they leave params() and the gradient. Throws listing the names when none matches.
  // Recorded in the model file ("parameters.fixed").
  void fix(const std::string& pattern);
  const std::vector<std::string>& fixed_names() const { return fixed_.names(); }
  // Which entries of the full vector are fixed (for an objective evaluated elsewhere, as
  // over MPI ranks, that must pack theta exactly as objective() does).
  const FixedParameters& fixed() const { return fixed_; }
  // Every parameter, fixed ones included, in the packed order above.
  Index full_num_params() const;
  Eigen::VectorXd full_params() const;
  void set_full_params(const Eigen::VectorXd& theta);
  std::vector<std::string> full_param_names() const;
  // The parameters as an objective evaluated elsewhere takes them (over MPI ranks,
  // lib/parallel): every latent column explicit,
  //   [ X (N x q, column-major) | term 0's | term 1's | ... ],
  // the constrained columns of X the back-constraints' outputs at the current parameters
  // (set_full_params maps them). Without back-constraints it is full_params().
  Index latent_layout_size() const;
  Eigen::VectorXd latent_layout() const;
  // A gradient in that layout, at the current parameters, in the packed (full_params)
  // layout by the chain rule, as objective() forms its own.
  Eigen::VectorXd packed_gradient(const Eigen::VectorXd& latent_layout_gradient) const;
  // Value of each term at the current parameters, by name (for reports).
  std::vector<std::pair<std::string, double>> term_values();

  void add_term(std::unique_ptr<ObjectiveTerm> term);
  // Constrains latent dimensions by mappings, fitted (least squares) to the current X so
  // that training starts where the initialisation put it. Replaces earlier constraints.
  void set_back_constraints(constraints::BackConstraintSet set);
  const constraints::BackConstraintSet& back_constraints() const { return back_constraints_; }
  // The latent dimensions that are free parameters.
  const std::vector<int>& free_dims() const { return free_dims_; }
  const std::vector<std::unique_ptr<ObjectiveTerm>>& terms() const { return terms_; }
  // The first term of type T (GpdmPrior, GaussianPrior, ...), or null when there is none:
  // the one place that asks a term for its type.
  template <class T>
  T* find_term() const {
    for (const auto& t : terms_)
      if (auto* found = dynamic_cast<T*>(t.get())) return found;
    return nullptr;
  }
  GpMapping& mapping() { return *mapping_; }

  const Eigen::MatrixXd& X() const { return X_; }
  void set_X(const Eigen::MatrixXd& X);
  const Eigen::MatrixXd& Y() const { return Y_; }
  const Normalisation& normalisation() const { return norm_; }
  // Says the rows are BVH pose vectors of `hierarchy` (Normalisation::bvh_hierarchy);
  // tclvm::Error when its channels are not the data's columns.
  void set_bvh_hierarchy(const std::string& hierarchy);
  const ModelConfig& config() const { return config_; }
  compute::Backend& backend() { return backend_; }

  // Posterior mean of the poses at new latent points, in ORIGINAL units (normalisation
  // undone), and the per-point variance of the normalised f.
  void predict(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean_raw, Eigen::VectorXd& variance);

  // Training state saved with the model (iterations done, objective, segment length).
  struct TrainingState {
    std::int64_t iterations = 0;
    double objective = 0;
    std::int64_t segment_length = 0;
    std::string termination;
    // Evaluations of the dynamics fit after the run (optimise/dynamics_fit.h); 0: not done.
    std::int64_t dynamics_fit = 0;
    // The L-BFGS engine of the last run ("nlopt", "eigen"; optimise/lbfgs.h); empty: not
    // trained yet, or a file from before the own engine (NLopt then).
    std::string optimiser;
  };
  TrainingState training;

  void save(const std::string& path) const;
  Archive to_archive() const;
  // Rebuilds the model on a backend after validate_model_archive. Throws naming the file
  // and the record when a record is inconsistent or a term kind is unknown.
  static std::unique_ptr<LatentVariableModel> load(compute::Backend& backend, const std::string& path);
  static std::unique_ptr<LatentVariableModel> from_archive(compute::Backend& backend, const Archive& a);

 private:
  compute::Backend& backend_;
  ModelConfig config_;
  Eigen::MatrixXd Y_;
  Normalisation norm_;
  Eigen::MatrixXd X_, dX_;
  GpMapping* mapping_ = nullptr;
  std::vector<std::unique_ptr<ObjectiveTerm>> terms_;
  Eigen::VectorXd dterm_;
  constraints::BackConstraintSet back_constraints_;
  std::vector<int> free_dims_;  // all of 0..q-1 without back-constraints
  FixedParameters fixed_;
  double full_objective(const Eigen::VectorXd& theta, Eigen::VectorXd* grad);
  void prepare_terms(bool with_gradient);
  // dL/dX into the packed vector's head (its X columns and back-constraint parameters).
  void pack_latent_gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> head) const;
  Index terms_num_params() const;
  void refresh_fixed();  // after the list of parameters changed
  Index latent_params() const { return X_.rows() * static_cast<Index>(free_dims_.size()); }
  static std::unique_ptr<LatentVariableModel> rebuild(compute::Backend& backend, const Archive& a);
};

// tclvm::Error naming `path` and `who` unless the model's rows are the poses as given
// (PoseFrame::World): reconstruction (tclvm reconstruct, explore --reconstruct) compares
// them with a trial's own vectors, which are never in a heading frame.
void require_world_pose_frame(const LatentVariableModel& m, const std::string& path, const std::string& who);

}  // namespace tclvm::model
