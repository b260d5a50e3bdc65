#include "missing_data/flags.h"

#include <algorithm>
#include <boost/program_options.hpp>
#include <iostream>
#include <sstream>

#include "compute/make_backend.h"
#include "common/driver.h"
#include "common/gplvm_method.h"
#include "common/missing_data_methods.h"
#include "util/error.h"
#include "util/lists.h"

namespace po = boost::program_options;

namespace tclvm::missing_data {

std::optional<int> parse_flags(int argc, char** argv, Flags& f) {
  std::string latent_dims = "3,4,5", reconstruction = "all", dynamics_choice = "evidence";
  po::options_description opts(
      "missing_data: the missing-data experiment (Table 1 of the paper)\n"
      "usage: missing_data --method nn|gplvm|all [--latent-dims 3,4,5] [--inducing M] [--iterations K]\n"
      "                    [--reconstruction authors,per-frame,sequence|all] [--seed S] [--seeds N]\n"
      "                    [--device D] [--data DIR] [--test-sequence NN] [--missing-from FRAME]\n"
      "                    [--metric-weights] [--learn-scales] [--dynamics-starts] [--per-activity-inducing]\n"
      "                    [--dynamics-choice evidence|validation] [--out DIR] [--append]\n"
      "options");
  opts.add_options()("help,h", "print this help")
      ("method", po::value<std::string>(&f.method)->required(), ("reconstruction method; accepted: " + join(experiments::accepted_methods())).c_str())
      ("latent-dims", po::value<std::string>(&latent_dims)->default_value("3,4,5"), "GP-LVM latent dimensions q (comma-separated)")
      ("inducing", po::value<int>(&f.inducing)->default_value(0), "inducing points M in the mapping and the dynamics "
                                                                 "(0: the protocol's, 200 for q = 4, else 100)")
      ("iterations", po::value<long>(&f.iterations)->default_value(1000), "L-BFGS evaluations of training")
      ("reconstruction", po::value<std::string>(&reconstruction)->default_value("all"),
       "GP-LVM reconstructions, comma-separated: authors (the published procedure: the whole test sequence jointly, "
       "joint posterior covariance + dynamics) | per-frame (each frame alone) | sequence (per-frame likelihoods + "
       "per-step dynamics, from the per-frame solution) | all")
      ("reconstruction-iterations", po::value<long>(&f.reconstruction_iterations)->default_value(200),
       "L-BFGS evaluations per frame (per-frame) or per trajectory (authors, sequence)")
      ("point-starts", po::value<int>(&f.point_starts)->default_value(1),
       "per-frame optimisation from the K best inducing points, best optimum kept (1: the best one only)")
      ("metric-weights", po::bool_switch(&f.metric_weights), experiments::kMetricWeightsHelp)
      ("learn-scales", po::bool_switch(&f.learn_scales), experiments::kLearnScalesHelp)
      ("dynamics-starts", po::bool_switch(&f.dynamics_starts), experiments::kDynamicsStartsHelp)
      ("per-activity-inducing", po::bool_switch(&f.per_activity_inducing), experiments::kPerActivityInducingHelp)
      ("dynamics-choice", po::value<std::string>(&dynamics_choice)->default_value("evidence"),
       experiments::kDynamicsChoiceHelp)
      ("seed", po::value<unsigned>(&f.seed)->default_value(1), "seed of the MLP back-constraint's random hidden layer")
      ("seeds", po::value<int>(&f.seeds)->default_value(1), "train each q with seeds S, S+1, ..., S+N-1 and report mean and spread")
      ("device", po::value<std::string>(&f.device)->default_value(""), compute::kDeviceFlagHelp)
      ("data", po::value<std::string>(), "CMU subject-35 folder (35.asf and 30fps/35_NN.amc, or a folder holding cmu35/); "
                                         "default $TCLVM_DATA, else the embedded generated gait")
      ("test-sequence", po::value<int>(&f.test_sequence)->default_value(29), "CMU test trial 35_NN (the others of the protocol's 31 train)")
      ("missing-from", po::value<long>(&f.missing_from)->default_value(63),
       "1-based frame of the test trial's 59-dim sequence from which the parts are removed")
      ("no-plots", po::bool_switch(&f.no_plots), "write the trajectory CSVs but do not run the plot script")
      ("out", po::value<std::string>(&f.out_dir)->default_value("./out"), "folder for missing_data.csv, trajectories and plots")
      ("append", po::bool_switch(&f.append), "append the rows to an existing missing_data.csv (default: the run writes it anew)");
  po::variables_map vm;
  if (auto stop = experiments::parse_driver_flags("missing_data", argc, argv, opts, vm)) return stop;
  if (vm.count("data")) f.data = vm["data"].as<std::string>();
  f.test_sequence_given = !vm["test-sequence"].defaulted();
  f.missing_from_given = !vm["missing-from"].defaulted();
  const auto& accepted = experiments::accepted_methods();
  if (std::find(accepted.begin(), accepted.end(), f.method) == accepted.end()) {
    std::cerr << "missing_data: --method " << f.method << ": accepted values are " << join(accepted) << "\n";
    return 2;
  }
  if (auto bad = experiments::parse_procedure_list(reconstruction, f.procedures)) {
    std::cerr << "missing_data: " << *bad << "\n";
    return 2;
  }
  if (f.iterations < 1 || f.reconstruction_iterations < 1 || f.seeds < 1 || f.inducing < 0 || f.point_starts < 1) {
    std::cerr << "missing_data: --iterations, --reconstruction-iterations and --seeds and --point-starts must be >= 1, --inducing >= 0\n";
    return 2;
  }
  if (f.point_starts > 1 && f.dynamics_starts) {
    std::cerr << "missing_data: --point-starts " << f.point_starts
              << " and --dynamics-starts choose the starts two ways (each frame's K best, or one path); give one\n";
    return 2;
  }
  try {
    f.latent_dims = experiments::parse_int_list("latent-dims", latent_dims, 1, 59);
    f.dynamics_choice = infer::parse_dynamics_criterion(dynamics_choice, "--dynamics-choice");
  } catch (const Error& e) {
    std::cerr << "missing_data: " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace tclvm::missing_data
