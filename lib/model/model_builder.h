#pragma once
// One place that turns a model description (what `tclvm train` flags and the experiment
// drivers ask for) into a LatentVariableModel: the GP mapping, the back-constraints of
// chosen latent dimensions, and the GPDM dynamics of each activity.
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "model/gpdm_prior.h"
#include "model/latent_variable_model.h"

namespace tclvm::model {

// "none" | "rbf:INVERSE_WIDTH" (kernel regression on the normalised poses) | "mlp:H".
struct BackConstraintSpec {
  std::string kind = "none";
  double inverse_width = 0;  // rbf
  int hidden_units = 0;      // mlp
  // Throws naming the text and the accepted forms.
  static BackConstraintSpec parse(const std::string& text);
  std::string str() const;
};

struct ModelSpec {
  ModelConfig model;                     // latent dimension, inducing points, mapping, init
  BackConstraintSpec back_constraint;    // on every latent dimension
  std::string dynamics = "none";         // "none" | "gp" (exact) | "gp-fitc"
  DynamicsConfig dynamics_config;        // its approx is set from `dynamics`
  // The published Table 1 configuration (missing-data-protocol.md) at latent dimension q
  // with M inducing points in both GPs.
  static ModelSpec published_table1(Index q, Index M);
};

// Y: normalised N x D; sequences: consecutive blocks of Y with activity labels (needed
// when dynamics are on). Throws naming the field when the spec is inconsistent.
std::unique_ptr<LatentVariableModel> build_model(compute::Backend& backend, const ModelSpec& spec,
                                                 const Eigen::MatrixXd& Y, Normalisation normalisation,
                                                 const std::vector<Sequence>& sequences);

}  // namespace tclvm::model
