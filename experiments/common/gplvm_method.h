#pragma once
// The GP-LVM rows of the missing-data experiment: train the published Table 1
// configuration (model_builder.h, published_table1) on the protocol's normalised training
// set, then reconstruct each missing set of the test trial with the authors' procedure,
// the per-frame one and/or the sequence variant (lib/infer/reconstruct.h), under the
// dynamics of the activity that explains the test trial's complete frames best.
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "common/missing_data_methods.h"
#include "data/missing_data_protocol.h"
#include "infer/dynamics_choice.h"
#include "optimise/train_config.h"

namespace tclvm::experiments {

struct GplvmOptions {
  int latent_dim = 3;              // q
  int inducing = 100;              // M, in the mapping and in the dynamics
  long iterations = 1000;          // L-BFGS evaluations of training
  unsigned seed = 1;               // the MLP back-constraint's random hidden layer
  std::string device;              // compute::make_backend spec ("" = default)
  bool authors = true;             // the published procedure (joint posterior covariance)
  bool per_frame = true;           // each frame on its own
  bool sequence = true;            // the variant: per-frame likelihoods + per-step dynamics
  long reconstruction_iterations = 200;
  // After training, the dynamics hyperparameters converged with X held (TrainConfig::dynamics_fit).
  long dynamics_fit = optimise::TrainConfig{}.dynamics_fit;
  // Starts of the per-frame optimisation: 1 = the best inducing point only; K > 1 = the K
  // best inducing points, each optimised, the best optimum kept (beyond the paper; the rows
  // are labelled per-frame-kK and sequence-kK).
  int point_starts = 1;
  // crossval --diagnostics. A diagnostic row, not a reconstruction (label "oracle-latent"): for each removed frame,
  // the mapping's mean at the training latent point whose predicted removed columns are
  // nearest their true values (raw units, which no procedure sees). It is the least error
  // the mapping reaches on the training points, as nearest neighbour's is the training
  // frames': at or above nearest neighbour's, the mapping cannot represent the held-out
  // motion better than a copy; far below the procedures', finding the latent points from
  // the present columns is what loses.
  bool oracle_latent = false;
  // Where every procedure's frames start (and choose_dynamics' too): false = the protocol's,
  // the mapping's inducing inputs; true = every training latent point (beyond the paper: a
  // start for each phase of each training trial; the rows are labelled authors-x,
  // per-frame-x, sequence-x).
  bool training_starts = false;
  // Every procedure's likelihood weighs each column's residual as the RMS metric (and
  // nearest neighbour) do, in raw units, instead of in the normalised units the model was
  // trained in (beyond the paper; rows labelled authors-w, per-frame-w, sequence-w).
  bool metric_weights = false;
  // The mapping learns one scale per output column (GpMappingConfig::learn_scales, beyond the
  // paper), and every procedure weighs the columns by them; rows labelled authors-s, ...
  bool learn_scales = false;
  // The mapping's inducing points are split equally over the activities, evenly spaced
  // within each (model::InducingPlacement::PerActivity, beyond the paper), not evenly spaced
  // over all frames; rows labelled authors-a, per-frame-a, sequence-a.
  bool per_activity_inducing = false;
  // Every procedure's frames start at the candidates chosen for the whole test sequence at
  // once under the chosen activity's dynamics (infer/dynamics_starts.h), not each frame at its
  // own best (beyond the paper; rows labelled authors-d, per-frame-d, sequence-d).
  bool dynamics_starts = false;
  // How each test trial's dynamics are chosen (infer/dynamics_choice.h): the evidence of its
  // complete frames, or (beyond the paper) validation, each missing set rehearsed on them;
  // rows labelled authors-v, per-frame-v, sequence-v.
  infer::DynamicsCriterion dynamics_choice = infer::DynamicsCriterion::Evidence;
  long progress_every = 50;        // a progress line every this many evaluations (0: none)
  std::ostream* log = nullptr;     // where progress goes (none: quiet)
};

// The help of --metric-weights and --learn-scales, in every driver that takes them
// (missing_data, crossval).
extern const char* const kMetricWeightsHelp;
extern const char* const kLearnScalesHelp;
extern const char* const kDynamicsStartsHelp;
extern const char* const kPerActivityInducingHelp;
extern const char* const kDynamicsChoiceHelp;

// The suffix of the rows' labels that says which variants beyond the paper made them:
// "-s" (learned output scales), "-a" (inducing points per activity), "-x" (training starts),
// "-w" (the metric's weights), "-d" (the dynamics' starts), "-v" (the dynamics chosen by
// validation), in that order.
std::string variant_suffix(const GplvmOptions& options);

// A GP-LVM trained on a protocol's training set (with its normalisation), ready to
// reconstruct the test trial of any protocol that shares that training set.
class TrainedGplvm {
 public:
  TrainedGplvm(const data::MissingDataProtocol& p, const GplvmOptions& options);
  ~TrainedGplvm();
  TrainedGplvm(TrainedGplvm&&) noexcept;
  // One Reconstruction per procedure asked for (see gplvm()). p.normalisation must be the
  // one the model was trained with (tclvm::Error otherwise).
  std::vector<Reconstruction> reconstruct(const data::MissingDataProtocol& p) const;
  double train_seconds() const;
  // The oracle-latent diagnostic row (GplvmOptions::oracle_latent) of p's test trial.
  Reconstruction oracle_latent(const data::MissingDataProtocol& p) const;
  long evaluations() const;  // L-BFGS evaluations of training

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// One Reconstruction per procedure asked for ("authors", "per-frame", "sequence", then the
// "oracle-latent" diagnostic when asked for), method
// "gplvm", with latent_dim, inducing, seed and train_seconds set. The training set must
// carry activity labels (the dynamics are per activity); the test trial's own label is
// not used (choose_dynamics decides, and the choice is logged and kept in the rows).
std::vector<Reconstruction> gplvm(const data::MissingDataProtocol& p, const GplvmOptions& options);

// The protocol's default M for a latent dimension: 200 for q = 4, else 100.
int published_inducing(int q);

}  // namespace tclvm::experiments
