#pragma once
// What a training run is asked for, as `tclvm train` takes it from flags and Python's
// tclvm.train from keyword arguments: one set of typed fields, one validation, one
// translation into the model builder's spec and the trainer's options, so that the two
// front ends cannot drift apart. The choices stay text here, as both front ends take them;
// model/options.h parses them. Messages name the CLI flag; the Python keyword is the
// flag's name with '_' for '-' (--latent-dim: latent_dim).
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "data/normalisation.h"
#include "model/latent_variable_model.h"
#include "model/model_builder.h"
#include "optimise/train.h"

namespace tclvm::optimise {

struct TrainConfig {
  Eigen::Index latent_dim = 3;                // --latent-dim, q
  Eigen::Index inducing = 100;                // --inducing, M (FITC)
  bool free_inducing = false;                 // --free-inducing: optimise Z (default: tied to frames)
  std::string inducing_placement = "spaced";  // --inducing-placement: spaced | per-activity (model/options.h)
  long iterations = 1000;                     // --iterations: L-BFGS evaluations, total
  std::string approx = "fitc";                // --approx: fitc | full
  std::string kernel = "sum(rbf,bias,white)"; // --kernel: the mapping's covariance
  std::string init = "pca";                   // --init: pca | random
  double beta = 1e3;                          // --beta: initial noise precision
  bool no_hyperprior = false;                 // --no-hyperprior: drop the eq. 5 prior (mapping and dynamics)
  bool no_latent_prior = false;               // --no-latent-prior: drop the N(0, I) prior on X
  bool learn_scales = false;                  // --learn-scales: one learned scale per output column (gp_mapping.h)
  std::string dynamics = "none";              // --dynamics: none | gp | gp-fitc
  bool dynamics_diff = false;                 // --dynamics-diff: outputs x[t+1] - x[t]
  Eigen::Index dynamics_inducing = 100;       // --dynamics-inducing
  bool fixed_dynamics = false;                // --fixed-dynamics
  std::string back_constraint = "none";       // --back-constraint: none | rbf:W | mlp:H
  // --seed, the random initialisation's; wider than the model's unsigned seed, so that a
  // negative value is refused rather than wrapped.
  long long seed = 1;
  long checkpoint_every = 0;                  // --checkpoint-every (0: at the end and on signals)
  // --restart-every: L-BFGS starts afresh every K iterations (the points an interrupted run
  // resumes from exactly); 0: one L-BFGS run, as the experiment drivers train (a resume then
  // keeps the best point but starts a new L-BFGS memory); -1 (not given): segment_length().
  long restart_every = -1;
  std::vector<std::string> fix;               // --fix NAME (repeatable): parameters held fixed
  // --dynamics-fit K: after training, the dynamics hyperparameters converged with X held,
  // in at most K evaluations of the dynamics term (optimise/dynamics_fit.h); 0: not.
  long dynamics_fit = 500;
  // --optimiser: auto | nlopt | eigen, the L-BFGS engine (optimise/lbfgs.h's LbfgsEngine;
  // auto: NLopt up to its kMaxLbfgsParameters, the own engine above).
  std::string optimiser = "auto";

  // The published Table 1 model (model::ModelSpec::published_table1, the missing_data
  // driver's) as these fields, read off that spec, so that Python's tclvm.published_table1()
  // and examples/table1.py build exactly the driver's model. The run's fields (iterations,
  // seed, checkpoints) keep their defaults. A test holds model_spec() of it to the driver's
  // model byte for byte, which catches a setting of the spec these fields cannot say. It
  // trains as the driver does, in one L-BFGS run (restart_every 0: the restarts of segments
  // change the iterates after the first).
  static TrainConfig published_table1(Eigen::Index q, Eigen::Index M);

  // Throws tclvm::Error naming the flag, its value and what is accepted. activity_labels:
  // the caller labels sequences with activities (--activities), which only dynamics use.
  void validate(bool activity_labels = false) const;
  // A resumed model keeps what its file holds fixed: --fix with a resume is refused.
  void check_resume() const;
  // How a front end names what it was given: `tclvm train`'s "--latent-dim" and "--resume",
  // Python's "q" (the keyword as the caller wrote it) and "resume=".
  struct OptionNames {
    std::function<std::string(const std::string& field)> option;  // a field's name ("latent_dim")
    std::string resume;
  };
  // A resumed training continues the model in `file`: of the fields the caller set (`given`,
  // by field name), one that says what the model is must agree with the file (latent_dim,
  // inducing, approx, init, seed, beta, the priors...), one that would change its structure
  // (kernel, dynamics, back-constraint) is refused, and the run's own (iterations,
  // checkpoint_every, restart_every, optimiser, dynamics_fit) go on. Throws tclvm::Error
  // naming the option as the front end spells it; both front ends call this one check.
  void check_resume_against(const model::LatentVariableModel& m, const std::string& file,
                            const std::set<std::string>& given, const OptionNames& names) const;
  model::ModelSpec model_spec() const;
  // Segments (lbfgs.h) are what make a resumed run exact: a signal rolls back to the start of
  // the current one. Without --checkpoint-every a run still has them, of this length, so that
  // Ctrl-C and --resume give the uninterrupted run bit for bit there too (issue #10), at the
  // cost of at most this many evaluations done again.
  static constexpr long kDefaultSegmentLength = 100;
  // restart_every when given, else checkpoint_every when given (checkpoints fall on segment
  // boundaries), else the default.
  long segment_length() const;
  // Checkpoints (the whole model file) go to checkpoint_path every checkpoint_every
  // iterations and on SIGINT/SIGTERM, in segments of segment_length().
  TrainOptions train_options(const std::string& checkpoint_path) const;
  // A new model on raw data (N x D, consecutive sequences of the given lengths and activity
  // labels), normalised per column by its mean and standard deviation as lib/data does;
  // `frame` says what the rows are (model::PoseFrame: Heading for data/heading_frame.h's).
  std::unique_ptr<model::LatentVariableModel> build(compute::Backend& backend, const Eigen::MatrixXd& Y_raw,
                                                    const std::vector<Eigen::Index>& lengths,
                                                    const std::vector<std::string>& activities,
                                                    model::PoseFrame frame = model::PoseFrame::World) const;
  // The same model from data normalised already by `norm` (Y = norm.apply(Y_raw)), as
  // training over MPI ranks fits it from every rank's statistics (parallel::fit_normalisation).
  std::unique_ptr<model::LatentVariableModel> build_normalised(compute::Backend& backend, const Eigen::MatrixXd& Y,
                                                               const data::Normalisation& norm,
                                                               const std::vector<Eigen::Index>& lengths,
                                                               const std::vector<std::string>& activities,
                                                               model::PoseFrame frame = model::PoseFrame::World) const;
};

}  // namespace tclvm::optimise
