// tclvm train's flags (train_flags.h).
#include "train_flags.h"

#include <algorithm>
#include <boost/program_options.hpp>
#include <iostream>
#include <sstream>

#include "compute/make_backend.h"
#include "covariance/registry.h"
#include "mocap/text.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::cli {

std::optional<int> parse_train_flags(const Args& args, TrainFlags& f) {
  po::options_description opts("tclvm train: fit a GP-LVM to motion data and save it");
  optimise::TrainConfig& cfg = f.cfg;
  opts.add_options()("help,h", "this help")
      ("data", po::value(&f.data)->multitoken(), "CMU-35 folder (or one holding cmu35/; its 31 training trials), or AMC files, or BVH files of one hierarchy (trials bvh_01.. in the order given); default $TCLVM_DATA, else the embedded generated gait")
      ("asf", po::value(&f.asf), "skeleton for AMC files given to --data (default: the ASF each header names)")
      ("latent-dim,q", po::value(&cfg.latent_dim)->default_value(3), "latent dimension q")
      ("inducing,M", po::value(&cfg.inducing)->default_value(100), "inducing points M (FITC)")
      ("free-inducing", po::bool_switch(&cfg.free_inducing), "optimise Z freely (default: tied to frames round(linspace(1,N,M)))")
      ("inducing-placement", po::value(&cfg.inducing_placement)->default_value(cfg.inducing_placement),
       "spaced | per-activity: the frames the inducing points are: evenly spaced over all frames (published), or M "
       "split equally over the activities (--activities) and evenly spaced within each, so that a short activity "
       "gets as many as a long one (beyond the paper)")
      ("iterations", po::value(&cfg.iterations)->default_value(1000), "L-BFGS iterations (objective evaluations), total")
      ("approx", po::value(&cfg.approx)->default_value("fitc"), "fitc | full")
      ("kernel", po::value(&cfg.kernel)->default_value(cfg.kernel),
       ("the mapping's covariance, a spec such as sum(product(rbf,linear),white) or sum(rbfard,bias,white); names: " +
        covariance::kernel_names()).c_str())
      ("init", po::value(&cfg.init)->default_value("pca"), "pca | random")
      ("beta", po::value(&cfg.beta)->default_value(1e3), "initial noise precision")
      ("no-hyperprior", po::bool_switch(&cfg.no_hyperprior), "drop the eq. 5 prior on the hyperparameters (mapping and dynamics)")
      ("no-latent-prior", po::bool_switch(&cfg.no_latent_prior),
       "drop the N(0, I) prior on the latent points (with --no-hyperprior and dynamics: the authors' objective)")
      ("learn-scales", po::bool_switch(&cfg.learn_scales),
       "learn one scale per output column (GPmat's learnScales): a column the latent space explains poorly gets a "
       "larger variance and weighs less, in training and in reconstruction")
      ("dynamics", po::value(&cfg.dynamics)->default_value("none"), "none | gp | gp-fitc: a GPDM prior (eq. 3) per activity, never across trials")
      ("dynamics-diff", po::bool_switch(&cfg.dynamics_diff), "dynamics outputs x[t+1] - x[t] (as the published Table 1 runs), not x[t+1]")
      ("dynamics-inducing", po::value(&cfg.dynamics_inducing)->default_value(100), "inducing points of each activity's FITC dynamics")
      ("fixed-dynamics", po::bool_switch(&cfg.fixed_dynamics), "hold the dynamics hyperparameters at their initial values (0.2, 0.01, 0.95)")
      ("dynamics-fit", po::value(&cfg.dynamics_fit)->default_value(500),
       "after training, converge the dynamics hyperparameters with the latent points held, in at most K evaluations "
       "of the dynamics term (0: not; 1000 joint iterations leave them far from their optimum)")
      ("activities", po::value(&f.activities), "activity labels by trial number, e.g. \"walk:01-16,28,30-34 run:17-26\" (default: CMU-35's walk/run labels)")
      ("back-constraint", po::value(&cfg.back_constraint)->default_value("none"), "none | rbf:INVERSE_WIDTH | mlp:HIDDEN_UNITS: latent points as a function of the pose (section 5)")
      ("pose-frame", po::value(&f.pose_frame)->default_value(f.pose_frame),
       "world | heading: the poses as captured (the missing-data protocol's vector), or with the root's step and "
       "turn relative to the body's heading, so that trials going different ways share their steps (for "
       "simulation and the explorer; tclvm reconstruct refuses such a model)")
      ("out,o", po::value(&f.out), "model file to write (.tclvm)")
      ("device", po::value(&f.device), compute::kDeviceFlagHelp)
      ("seed", po::value(&cfg.seed)->default_value(1), "seed of the random initialisation")
      ("checkpoint-every", po::value(&cfg.checkpoint_every)->default_value(0), "write --out every K iterations (0: only at the end and on SIGINT/SIGTERM)")
      ("restart-every", po::value(&cfg.restart_every),
       "L-BFGS starts afresh every K iterations, where an interrupted run resumes exactly (default: --checkpoint-every, "
       "else 100); 0: one L-BFGS run, as missing_data trains (a resume then keeps the best point, not L-BFGS's memory)")
      ("optimiser", po::value(&cfg.optimiser)->default_value(cfg.optimiser),
       ("auto | nlopt | eigen: the L-BFGS taking the steps; auto: NLopt's up to its " +
        std::to_string(optimise::kMaxLbfgsParameters) +
        " parameters (an int in it overflows beyond), the own one over Eigen vectors above")
           .c_str())
      ("resume", po::value(&f.resume), "continue training from this model/checkpoint file")
      ("fix", po::value(&cfg.fix)->composing(), "hold a parameter at its initial value (repeatable; a name as --check-gradients prints it, e.g. \"mapping.log white.variance\", or a glob: \"dynamics.*\")")
      ("check-gradients", po::bool_switch(&f.check_gradients), "finite-difference check of the objective's gradient first (slow for large N)");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(opts).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::ostringstream s;
    s << e.what() << "\n" << opts;
    throw Error(s.str());
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  for (const auto& [name, value] : vm)
    if (!value.defaulted()) f.given.insert(name);
  if (f.out.empty()) throw Error("--out is required (the model file to write)");
  // -1 is the config's "not given" (then --checkpoint-every's, or 100); given, it is refused
  // as every other negative count is.
  if (f.given.count("restart-every") && cfg.restart_every < 0)
    throw Error("--restart-every " + std::to_string(cfg.restart_every) + ": must be >= 0 (0: one L-BFGS run)");
  if (f.given.count("dynamics-inducing") && cfg.dynamics != "gp-fitc")
    throw Error("--dynamics-inducing applies to --dynamics gp-fitc (the FITC dynamics), not --dynamics " + cfg.dynamics);
  cfg.validate(!f.activities.empty());  // a bad value fails before any data is read
  model::parse_pose_frame(f.pose_frame, "--pose-frame");
  if (!f.resume.empty()) cfg.check_resume();
  return std::nullopt;
}

void check_resume_flags(const TrainFlags& f, const model::LatentVariableModel& m) {
  const optimise::TrainConfig& cfg = f.cfg;
  const std::string& file = f.resume;
  std::set<std::string> fields;  // the flags given, as the config's field names
  for (std::string flag : f.given) {
    std::replace(flag.begin(), flag.end(), '-', '_');
    fields.insert(flag);
  }
  const auto flag_of = [](std::string field) {
    std::replace(field.begin(), field.end(), '_', '-');
    return "--" + field;
  };
  cfg.check_resume_against(m, file, fields, {flag_of, "--resume"});
  // The pose frame is the data's, not the config's (only the command line reads motion files).
  const std::string frame = model::to_string(m.normalisation().pose_frame);
  if (f.given.count("pose-frame") && f.pose_frame != frame)
    throw Error("--pose-frame " + f.pose_frame + " contradicts the model being resumed (" + file + " has " + frame +
                "); drop it, or train a new model without --resume");
  for (const char* flag : {"data", "asf", "activities"})
    if (f.given.count(flag))
      throw Error("--" + std::string(flag) + " cannot be given with --resume: the model being resumed (" + file +
                  ") keeps its own data and structure; drop the flag");
}

}  // namespace tclvm::cli
