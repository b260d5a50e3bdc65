#pragma once
// One place that turns a model description (what `tclvm train` flags and the experiment
// drivers ask for) into a LatentVariableModel: the GP mapping, the back-constraints of
// chosen latent dimensions, and the GPDM dynamics of each activity.
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "priors/gpdm_prior.h"
#include "model/latent_variable_model.h"
#include "model/options.h"

namespace tclvm::model {

// "none" | "rbf:INVERSE_WIDTH" (kernel regression on the normalised poses) | "mlp:H".
struct BackConstraintSpec {
  BackConstraintKind kind = BackConstraintKind::None;
  double inverse_width = 0;  // rbf
  int hidden_units = 0;      // mlp
  // The one parser of that text; throws "<where> '<text>': why (accepted: none,
  // rbf:INVERSE_WIDTH, mlp:HIDDEN_UNITS)", where names the flag (--back-constraint).
  static BackConstraintSpec parse(const std::string& text, const std::string& where = "--back-constraint");
  std::string str() const;
};

// Prior knowledge of the gait (section 6): the phase of every row of Y and the transition
// sets (rows where the right foot, and where the left foot, strikes the ground).
struct GaitKnowledge {
  Eigen::VectorXd phase;                          // N, radians
  std::vector<std::vector<Index>> transitions;    // rows of Y per set
  // N: gait cycles per frame of each row's trial (Features::GaitStyle needs it; may be empty
  // otherwise).
  Eigen::VectorXd cycle_rate;
  // N: each row's trial's mean root step per frame (Features::GaitSpeed needs it).
  Eigen::VectorXd step_length;
  bool empty() const { return phase.size() == 0; }
};

// The locally linear prior on one latent dimension (sections 5.1, 6.2).
struct LocallyLinearDimSpec {
  int dim = 0;
  Features features = Features::Pose;
  bool transitions = false;  // eq. 7: same-set transition points become neighbours
};

struct LocallyLinearSpec {
  std::vector<LocallyLinearDimSpec> dims;  // empty: no LLE prior
  int neighbours = 8;
  double regularisation = 1e-3;
  double sigma2 = 1;                       // global scaling of the prior
  double zeta = 0;                         // eq. 7
};

// A kernel-regression back-constraint on some latent dimensions (section 6.1): an RBF on
// the poses or the periodic similarity on cos / sin of the phase, optionally plus the
// transition similarity (eq. 6) on the frame index (their matrices add: "OR"; or the
// transitions replace the others at the transition frames).
struct DimBackConstraintSpec {
  std::vector<int> dims;
  Features features = Features::Pose;
  double inverse_width = 0.02;              // of the RBF on the chosen features
  bool transitions = false;
  double transition_inverse_width = 0.5;    // (frames^-2) RBF around each transition frame
  double transition_variance = 1;
  // The transition similarity replaces the others at the transition frames instead of adding
  // to them (constraints::KernelBackConstraint::Combination::TransitionsReplace): added, it
  // is one common offset for every transition frame of a set and cannot bring a walk's
  // contacts to a run's; replacing, it puts every frame of a set at one latent point.
  bool transitions_replace = false;
};

struct ModelSpec {
  ModelConfig model;                     // latent dimension, inducing points, mapping, init
  BackConstraintSpec back_constraint;    // on every latent dimension
  Dynamics dynamics = Dynamics::None;
  DynamicsConfig dynamics_config;        // its approx is set from `dynamics`
  // Topologically constrained models (sections 5-6); need GaitKnowledge when a phase
  // feature or transitions are used. Used instead of `back_constraint` when non-empty.
  std::vector<DimBackConstraintSpec> dim_back_constraints;
  LocallyLinearSpec locally_linear;
  // Start the latent dimensions that carry a phase feature at (s cos phase) or (s sin
  // phase), s the standard deviation of that PCA column: the closed-form LLE solution
  // for 1-D periodic features is not unique, and the circle is where both priors want it.
  bool phase_initialisation = true;
  // The published Table 1 configuration (missing-data-protocol.md) at latent dimension q
  // with M inducing points in both GPs.
  static ModelSpec published_table1(Index q, Index M);
  // The models of the paper's Figs. 2-3 in a 3-D latent space, exact GPs, one dynamics GP
  // per activity; topology on dims 1-2 (the last two), style on dim 0:
  //   gpdm                      Fig. 1(a): plain GPDM (Fig. 1(b) is bc-rbf)
  //   ll                        (a) LL-GPDM: Euclidean LLE prior on every dim
  //   ll-topology               (b) LLE with cos / sin phase features on dims 1, 2
  //   ll-topology-transitions   (c) (b) with transitions (eq. 7) on every dim
  //   bc-rbf                    (d) back-constrained GPDM, RBF mapping on the poses
  //   bc-topology               (e) periodic mappings on dims 1, 2, RBF on dim 0
  //   bc-topology-transitions   (f) (e) plus the transition similarity on every dim
  //   hybrid                    Fig. 3: LLE (poses) on dim 0, periodic + transition mappings on 1, 2
  // Throws listing the kinds.
  static ModelSpec paper_figure(const std::string& kind);
  static const std::vector<std::string>& paper_figure_kinds();
  // What can be checked without the data: the latent dimensions each prior and
  // back-constraint names, their widths, one way of back-constraining. Throws naming the
  // field; build_model calls it first.
  void validate() const;
};

// Y: normalised N x D; sequences: consecutive blocks of Y with activity labels (needed
// when dynamics are on). Throws naming the field when the spec is inconsistent.
std::unique_ptr<LatentVariableModel> build_model(compute::Backend& backend, const ModelSpec& spec,
                                                 const Eigen::MatrixXd& Y, Normalisation normalisation,
                                                 const std::vector<Sequence>& sequences);
// The same with the gait knowledge the topology and transition constraints need.
std::unique_ptr<LatentVariableModel> build_model(compute::Backend& backend, const ModelSpec& spec,
                                                 const Eigen::MatrixXd& Y, Normalisation normalisation,
                                                 const std::vector<Sequence>& sequences,
                                                 const GaitKnowledge& gait);

}  // namespace tclvm::model
