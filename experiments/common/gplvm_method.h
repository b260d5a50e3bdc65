#pragma once
// The GP-LVM rows of the missing-data experiment: train the published Table 1
// configuration (model_builder.h, published_table1) on the protocol's normalised training
// set, then reconstruct each missing set of the test trial with the authors' per-frame
// procedure and/or the sequence-aware one (lib/infer/reconstruct.h).
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "common/missing_data_methods.h"
#include "data/missing_data_protocol.h"

namespace tclvm::experiments {

struct GplvmOptions {
  int latent_dim = 3;              // q
  int inducing = 100;              // M, in the mapping and in the dynamics
  long iterations = 1000;          // L-BFGS evaluations of training
  unsigned seed = 1;               // the MLP back-constraint's random hidden layer
  std::string device;              // compute::make_backend spec ("" = default)
  bool point = true;               // the authors' procedure
  bool sequence = true;            // the sequence-aware variant
  long reconstruction_iterations = 200;
  // Starts of the per-frame optimisation: 1 = the authors' procedure (the best inducing
  // point only); K > 1 = the K best inducing points, each optimised, the best optimum kept
  // (beyond the paper; the rows are labelled point-kK and sequence-kK).
  int point_starts = 1;
  long progress_every = 50;        // a progress line every this many evaluations (0: none)
  std::ostream* log = nullptr;     // where progress goes (none: quiet)
};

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
  long evaluations() const;  // L-BFGS evaluations of training

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// One Reconstruction per procedure asked for ("point" first, then "sequence"), method
// "gplvm", with latent_dim, inducing, seed and train_seconds set. The training set must
// carry activity labels (the dynamics are per activity) and the test trial's activity
// must be one of them.
std::vector<Reconstruction> gplvm(const data::MissingDataProtocol& p, const GplvmOptions& options);

// The protocol's default M for a latent dimension: 200 for q = 4, else 100.
int published_inducing(int q);

}  // namespace tclvm::experiments
