#include "crossval/flags.h"

#include <boost/program_options.hpp>
#include <iostream>

#include "common/driver.h"
#include "compute/make_backend.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::crossval {

std::optional<int> parse_flags(int argc, char** argv, Flags& f) {
  experiments::GplvmOptions& g = f.gplvm;
  std::string dynamics_choice = "evidence";
  po::options_description opts(
      "crossval: every trial held out in turn (the Table 1 task on each trial's last third)\n"
      "usage: crossval [--data DIR] [--trials all|N,N,...] [--latent-dim 3] [--inducing M] [--iterations K]\n"
      "                [--reconstruction-iterations K] [--dynamics-fit K] [--diagnostics]\n"
      "                [--training-starts] [--metric-weights] [--learn-scales]\n"
      "                [--dynamics-starts] [--per-activity-inducing]\n"
      "                [--dynamics-choice evidence|validation] [--jobs N] [--out DIR]\n"
      "options");
  opts.add_options()("help,h", "print this help")
      ("data", po::value<std::string>(&f.data), "CMU subject-35 folder (default $TCLVM_DATA, else the embedded generated gait)")
      ("trials", po::value<std::string>(&f.trials)->default_value("all"),
       "trials to hold out: all, or comma-separated numbers (CMU 35_NN; generated: 1-based index)")
      ("latent-dim", po::value<int>(&g.latent_dim)->default_value(3), "latent dimension q")
      ("inducing", po::value<int>(&g.inducing)->default_value(100), "inducing points in the mapping and the dynamics")
      ("iterations", po::value<long>(&g.iterations)->default_value(1000), "L-BFGS evaluations of training")
      ("reconstruction-iterations", po::value<long>(&g.reconstruction_iterations)->default_value(200),
       "L-BFGS evaluations of each reconstruction")
      ("dynamics-fit", po::value<long>(&g.dynamics_fit)->default_value(g.dynamics_fit),
       "after training, evaluations of the dynamics hyperparameters' fit with X held (0: none)")
      ("diagnostics", po::bool_switch(&g.oracle_latent),
       "also two diagnostic rows per trial (not reconstructions): oracle-latent, the mapping's mean at the training "
       "latent point that predicts the removed columns' true values best (its error floor there), and nn-normalised, "
       "nearest neighbour by distances in the normalised units the model's likelihood weighs the columns by")
      ("training-starts", po::bool_switch(&g.training_starts),
       "start every frame at the best of all training latent points instead of the inducing inputs (the protocol's); "
       "rows labelled authors-x, per-frame-x, sequence-x")
      ("metric-weights", po::bool_switch(&g.metric_weights), experiments::kMetricWeightsHelp)
      ("learn-scales", po::bool_switch(&g.learn_scales), experiments::kLearnScalesHelp)
      ("dynamics-starts", po::bool_switch(&g.dynamics_starts), experiments::kDynamicsStartsHelp)
      ("per-activity-inducing", po::bool_switch(&g.per_activity_inducing), experiments::kPerActivityInducingHelp)
      ("dynamics-choice", po::value<std::string>(&dynamics_choice)->default_value("evidence"),
       experiments::kDynamicsChoiceHelp)
      ("device", po::value<std::string>(&g.device)->default_value(""),
       (std::string(compute::kDeviceFlagHelp) + "; the same for every worker").c_str())
      ("jobs", po::value<int>(&f.jobs)->default_value(1), "trials trained at the same time (worker processes)")
      ("no-plots", po::bool_switch(&f.no_plots), "do not run the plot script")
      ("out", po::value<std::string>(&f.out_dir)->default_value("./out/crossval"), "folder for crossval.csv, trials/ and the plot");
  po::variables_map vm;
  if (auto stop = experiments::parse_driver_flags("crossval", argc, argv, opts, vm)) return *stop;
  if (f.jobs < 1 || g.dynamics_fit < 0 || g.iterations < 1 || g.reconstruction_iterations < 1 || g.inducing < 1 ||
      g.latent_dim < 1) {
    std::cerr << "crossval: --jobs, --iterations, --reconstruction-iterations, --inducing and --latent-dim must be >= 1, --dynamics-fit >= 0\n";
    return 2;
  }
  try {
    g.dynamics_choice = infer::parse_dynamics_criterion(dynamics_choice, "--dynamics-choice");
  } catch (const Error& e) {
    std::cerr << "crossval: " << e.what() << "\n";
    return 2;
  }
  g.progress_every = 0;  // workers report one line per trial, when it is done (run_trials)
  return std::nullopt;
}

}  // namespace tclvm::crossval
