// tclvm train: fits the GP-LVM (FITC or exact) with L-BFGS and writes a model file.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "compute/make_backend.h"
#include "covariance/registry.h"
#include "data/activities.h"
#include "data/cmu35.h"
#include "data/data_source.h"
#include "data/normalisation.h"
#include "data/training_set.h"
#include "mocap/motion.h"
#include "mocap/pose59.h"
#include "mocap/skeleton.h"
#include "motion_input.h"
#include "train_ranks.h"
#include "model/kernel_spec.h"
#include "model/latent_variable_model.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "optimise/train_config.h"
#include "priors/gpdm_prior.h"
#include "util/error.h"
#include "util/gradient_check.h"
#include "util/safe_file.h"

namespace po = boost::program_options;

namespace tclvm::cli {

namespace {
// AMC files given to --data, each a trial (against --asf or the skeleton its header names).
data::Dataset load_amc_files(const std::vector<std::string>& files, const std::string& asf) {
  data::Dataset d;
  for (const auto& f : files) {
    if (extension_of(f) != ".amc")
      throw Error("--data " + f + ": expected a CMU-35 folder or .amc files (got '" + extension_of(f) + "')");
    const mocap::Skeleton sk = mocap::read_asf(skeleton_for_amc(f, asf));
    mocap::check_pose59_layout(sk);
    const mocap::Motion m = mocap::read_amc(f, sk);
    if (m.frame_count() < 2) throw Error(f + ": a trial needs at least 2 frames for the pose vector");
    data::Trial t;
    t.name = std::filesystem::path(f).stem().string();
    t.activity = "unknown";
    t.Y = mocap::channels_to_pose59(m.channels);
    d.trials.push_back(std::move(t));
  }
  return d;
}

// The training trials --data names: AMC files, a CMU-35 folder's, or the embedded
// generated gait (data::load_training_set). With ranks, this rank reads only its block of
// them (balanced by file size, or frames), and rank 0 gets them all, in order
// (TrainRanks::gather).
data::Dataset load_training_data(const std::vector<std::string>& data, const std::string& asf, std::string& source,
                                 TrainRanks* ranks) {
  const auto bytes = [](const std::filesystem::path& f) {
    std::error_code ec;  // an unreadable file is reported by its reader, not here
    const auto n = std::filesystem::file_size(f, ec);
    return ec ? 0.0 : static_cast<double>(n);
  };
  data::Dataset ds;
  const bool files = data.size() > 1 || (data.size() == 1 && extension_of(data[0]) == ".amc");
  if (files) {
    std::vector<std::string> mine = data;
    if (ranks) {
      std::vector<double> weights;
      for (const auto& f : data) weights.push_back(bytes(f));
      const auto [first, last] = ranks->my_trials(weights);
      mine.assign(data.begin() + first, data.begin() + last);
    }
    ds = load_amc_files(mine, asf);
    source = std::to_string(data.size()) + " AMC file(s)";
  } else {
    const std::string flag = data.empty() ? "" : data[0];
    data::TrainingSetOptions o;
    o.cmu_label = "CMU subject 35 training trials";
    const auto dir = ranks ? data::resolve_cmu35_dir(data.empty() ? std::nullopt : std::optional<std::string>(flag))
                           : std::nullopt;
    if (dir) {
      std::vector<double> weights;
      for (const int t : o.cmu_trials) weights.push_back(bytes(data::cmu35_trial_path(*dir, t)));
      const auto [first, last] = ranks->my_trials(weights);
      o.cmu_trials.assign(o.cmu_trials.begin() + first, o.cmu_trials.begin() + last);
    }
    data::TrainingSet ts = data::load_training_set(flag, o);
    ds = std::move(ts.data);
    source = ts.source;
    if (ranks && !ts.cmu_dir) {  // the generated gait: every rank makes it, each keeps its block
      std::vector<double> weights;
      for (const auto& t : ds.trials) weights.push_back(static_cast<double>(t.frame_count()));
      const auto [first, last] = ranks->my_trials(weights);
      ds.trials = std::vector<data::Trial>(ds.trials.begin() + first, ds.trials.begin() + last);
    }
  }
  return ranks ? ranks->gather(std::move(ds)) : ds;
}

// A resumed training continues the model in the file: a flag that would describe another
// model is refused instead of silently ignored.
void check_resume_flags(const po::variables_map& vm, const model::LatentVariableModel& m, const std::string& file,
                        const optimise::TrainConfig& cfg) {
  const auto given = [&](const char* flag) { return vm.count(flag) && !vm[flag].defaulted(); };
  const auto contradicts = [&](const char* flag, const std::string& asked, const std::string& stored) {
    if (given(flag) && asked != stored)
      throw Error("--" + std::string(flag) + " " + asked + " contradicts the model being resumed (" + file +
                  " has " + stored + "); drop the flag, or train a new model without --resume");
  };
  const auto& c = m.config();
  contradicts("latent-dim", std::to_string(cfg.latent_dim), std::to_string(c.latent_dim));
  contradicts("approx", cfg.approx, model::to_string(c.mapping.approx));
  if (c.mapping.approx == model::Approximation::Fitc)
    contradicts("inducing", std::to_string(cfg.inducing), std::to_string(c.inducing));
  contradicts("init", cfg.init, model::to_string(c.init));
  contradicts("seed", std::to_string(cfg.seed), std::to_string(c.seed));
  contradicts("beta", std::to_string(cfg.beta), std::to_string(c.mapping.beta));
  if (cfg.free_inducing && c.tie_inducing)
    throw Error("--free-inducing contradicts the model being resumed (" + file + " has tied inducing points)");
  if (cfg.no_hyperprior && c.mapping.hyperprior)
    throw Error("--no-hyperprior contradicts the model being resumed (" + file + " has the eq. 5 hyperprior)");
  if (cfg.no_latent_prior && c.x_prior_variance > 0)
    throw Error("--no-latent-prior contradicts the model being resumed (" + file + " has the N(0, I) latent prior)");
  for (const char* flag : {"data", "asf", "dynamics", "dynamics-inducing", "activities", "back-constraint"})
    if (given(flag))
      throw Error("--" + std::string(flag) + " cannot be given with --resume: the model being resumed (" + file +
                  ") keeps its own data and structure; drop the flag");
  for (const char* flag : {"dynamics-diff", "fixed-dynamics"})
    if (vm.count(flag) && vm[flag].as<bool>())
      throw Error("--" + std::string(flag) + " cannot be given with --resume: the model being resumed (" + file +
                  ") keeps its own dynamics; drop the flag");
}

// A rank other than 0: its share of every evaluation rank 0 asks for, until training ends.
int serve_as_rank(TrainRanks& ranks, compute::Backend& backend) {
  ranks.attach(backend, nullptr);
  ranks.serve();
  ranks.report_timing();
  return 0;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}
}  // namespace

int run_train(const Args& args) {
  po::options_description opts("tclvm train: fit a GP-LVM to motion data and save it");
  std::vector<std::string> data;
  std::string asf, out, device, resume, activities;
  optimise::TrainConfig cfg;  // the model and run flags, shared with Python's tclvm.train
  bool check = false;
  opts.add_options()("help,h", "this help")
      ("data", po::value(&data)->multitoken(), "CMU-35 folder (or one holding cmu35/; its 31 training trials), or AMC files; default $TCLVM_DATA, else the embedded generated gait")
      ("asf", po::value(&asf), "skeleton for AMC files given to --data (default: the ASF each header names)")
      ("latent-dim,q", po::value(&cfg.latent_dim)->default_value(3), "latent dimension q")
      ("inducing,M", po::value(&cfg.inducing)->default_value(100), "inducing points M (FITC)")
      ("free-inducing", po::bool_switch(&cfg.free_inducing), "optimise Z freely (default: tied to frames round(linspace(1,N,M)))")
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
      ("dynamics", po::value(&cfg.dynamics)->default_value("none"), "none | gp | gp-fitc: a GPDM prior (eq. 3) per activity, never across trials")
      ("dynamics-diff", po::bool_switch(&cfg.dynamics_diff), "dynamics outputs x[t+1] - x[t] (as the published Table 1 runs), not x[t+1]")
      ("dynamics-inducing", po::value(&cfg.dynamics_inducing)->default_value(100), "inducing points of each activity's FITC dynamics")
      ("fixed-dynamics", po::bool_switch(&cfg.fixed_dynamics), "hold the dynamics hyperparameters at their initial values (0.2, 0.01, 0.95)")
      ("activities", po::value(&activities), "activity labels by trial number, e.g. \"walk:01-16,28,30-34 run:17-26\" (default: CMU-35's walk/run labels)")
      ("back-constraint", po::value(&cfg.back_constraint)->default_value("none"), "none | rbf:INVERSE_WIDTH | mlp:HIDDEN_UNITS: latent points as a function of the pose (section 5)")
      ("out,o", po::value(&out), "model file to write (.tclvm)")
      ("device", po::value(&device), "cpu | opencl | opencl:PLATFORM:DEVICE (default $TCLVM_DEVICE, else cpu)")
      ("seed", po::value(&cfg.seed)->default_value(1), "seed of the random initialisation")
      ("checkpoint-every", po::value(&cfg.checkpoint_every)->default_value(0), "write --out every K iterations (0: only at the end and on SIGINT/SIGTERM)")
      ("resume", po::value(&resume), "continue training from this model/checkpoint file")
      ("fix", po::value(&cfg.fix)->composing(), "hold a parameter at its initial value (repeatable; a name as --check-gradients prints it, e.g. \"mapping.log white.variance\", or a glob: \"dynamics.*\")")
      ("check-gradients", po::bool_switch(&check), "finite-difference check of the objective's gradient first (slow for large N)");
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
  if (out.empty()) throw Error("--out is required (the model file to write)");
  cfg.validate(!activities.empty());  // a bad value fails before any data is read
  if (!vm["kernel"].defaulted() && !resume.empty())
    throw Error("--kernel cannot change the kernel of a resumed model (it is in the model file)");
  if (!cfg.fix.empty() && !resume.empty())
    throw Error("--fix cannot change what a resumed model holds fixed (it is in the model file)");
  const long iterations = cfg.iterations, checkpoint_every = cfg.checkpoint_every;
  // Under `mpirun -np P` every rank runs this command (train_ranks.h); rank 0 writes.
  std::unique_ptr<TrainRanks> ranks;
  if (launched_with_several_ranks()) ranks = std::make_unique<TrainRanks>();
  auto backend = compute::make_backend(device);
  if (ranks && !ranks->root() && !resume.empty()) return serve_as_rank(*ranks, *backend);
  // Before any data is read or any iteration runs: a training whose result cannot be
  // written is not started, and a second training on the same --out refuses.
  std::optional<OutputLock> lock;
  if (!ranks || ranks->root()) {
    check_writable_output(out, "--out");
    lock.emplace(out);
  }
  std::unique_ptr<model::LatentVariableModel> m;
  double resumed_objective = 0;
  long resumed_iterations = 0;
  if (!resume.empty()) {
    m = model::LatentVariableModel::load(*backend, resume);
    check_resume_flags(vm, *m, resume, cfg);
    if (iterations <= m->training.iterations)
      throw Error("--iterations " + std::to_string(iterations) + " is the total to reach, and " + resume +
                  " has done " + std::to_string(m->training.iterations) + " already: ask for more than " +
                  std::to_string(m->training.iterations) + " to continue (nothing was changed)");
    resumed_objective = m->training.objective;
    resumed_iterations = m->training.iterations;
    std::printf("resuming %s at iteration %ld (objective %.6f)\n", resume.c_str(),
                static_cast<long>(m->training.iterations), m->training.objective);
    if (m->training.segment_length != cfg.segment_length())
      std::fprintf(stderr,
                   "note: the run was made in segments of %ld iterations, this one uses %ld (--checkpoint-every %ld); "
                   "it continues correctly but not bit for bit as the uninterrupted run would have\n",
                   static_cast<long>(m->training.segment_length), cfg.segment_length(), checkpoint_every);
  } else {
    std::string source;
    data::Dataset ds = load_training_data(data, asf, source, ranks.get());
    if (ranks && !ranks->root()) return serve_as_rank(*ranks, *backend);
    if (!activities.empty()) {
      const auto absent = data::apply_activity_map(ds, data::parse_activity_map(activities));
      if (!absent.empty()) {
        std::string list;
        for (int n : absent) list += " " + std::to_string(n);
        std::printf("note: --activities labels trials not in the data (ignored):%s\n", list.c_str());
      }
    }
    const data::Sequences seqs = ds.concatenate();
    const Eigen::MatrixXd& Yraw = seqs.Y;
    std::vector<Eigen::Index> lengths;
    for (int i = 0; i < seqs.sequence_count(); ++i) lengths.push_back(seqs.length(i));
    m = cfg.build(*backend, Yraw, lengths, seqs.activities);
    std::printf("data: %s, %ld frames x %ld dims, %zu trials\n", source.c_str(), static_cast<long>(Yraw.rows()),
                static_cast<long>(Yraw.cols()), ds.trials.size());
  }
  const auto& c = m->config();
  std::printf("model: %s, q = %ld, %s, kernel %s, %ld parameters, backend %s\n",
              model::to_string(c.mapping.approx).c_str(), static_cast<long>(c.latent_dim),
              c.mapping.approx == model::Approximation::Fitc ? (std::to_string(c.inducing) + (c.tie_inducing ? " tied" : " free") + " inducing points").c_str() : "exact",
              c.mapping.kernel.c_str(), static_cast<long>(m->num_params()), backend->name().c_str());
  if (ranks) {
    ranks->attach(*backend, m.get());
    std::string rows;
    for (const long n : ranks->rows_per_rank()) rows += " " + std::to_string(n);
    std::printf("MPI: %d ranks, rows per rank:%s\n", ranks->size(), rows.c_str());
  }
  // The objective the optimiser (and the gradient check) sees: the model's, or its sum over the ranks.
  const auto objective = [&](const Eigen::VectorXd& t, Eigen::VectorXd* g) {
    if (!ranks) return m->objective(t, g);
    const double v = ranks->objective(t, g);
    m->mapping().likelihood().set_jitter(ranks->jitter());  // so that checkpoints record it
    return v;
  };
  const auto jitter_grew = [&] { return ranks ? ranks->jitter_grew() : m->mapping().likelihood().jitter_grew(); };
  for (const auto& bc : m->back_constraints().mappings()) std::printf("back-constraint: %s\n", bc->name().c_str());
  if (!m->fixed_names().empty()) {
    std::printf("fixed: %zu parameter(s):", m->fixed_names().size());
    for (std::size_t i = 0; i < m->fixed_names().size() && i < 8; ++i) std::printf(" '%s'", m->fixed_names()[i].c_str());
    std::printf("%s\n", m->fixed_names().size() > 8 ? " ..." : "");
  }
  if (const auto* d = m->find_term<const model::GpdmPrior>()) {
    std::string acts;
    for (const auto& a : d->activities()) acts += " " + a;
    std::printf("dynamics: GPDM (%s%s) per activity:%s\n", model::to_string(d->config().approx).c_str(),
                d->config().difference ? ", differences" : "", acts.c_str());
  }
  if (check) {
    GradientCheckOptions go;
    go.names = m->param_names();
    const auto r = check_gradient(objective, m->params(), go);
    std::printf("%s\n", r.report(10).c_str());
    if (!r.ok) throw NumericalError("gradient check failed: the analytic gradient disagrees with finite differences");
  }
  optimise::TrainOptions o = cfg.train_options(out);
  if (ranks) o.objective = [&](const Eigen::VectorXd& t, Eigen::VectorXd& g) { return objective(t, &g); };
  bool warned = false;
  const long report_every = std::max<long>(1, iterations / 20);
  const optimise::Summary s = optimise::train(*m, o, [&](const optimise::Progress& p) {
    if (!warned && jitter_grew()) {
      std::fprintf(stderr, "warning: a Cholesky failed; jitter raised to %g (recorded in the model)\n",
                   m->mapping().likelihood().jitter());
      warned = true;
    }
    if (p.iteration % report_every == 0 || p.iteration == 1)
      std::printf("iter %6ld  objective %14.6f  |grad| %10.4g  %7.2f ms/iter  ETA %6.1f s\n", p.iteration,
                  p.objective, p.gradient_norm, 1e3 * p.seconds_per_iteration, p.eta_seconds);
    std::fflush(stdout);
  });
  if (ranks) {
    ranks->finish();
    ranks->report_timing();
  }
  std::printf("%s\n", s.brief_report().c_str());
  std::printf("iterations: asked for %ld in total, %ld done (%ld of them before this run)\n", iterations,
              s.iterations, resumed_iterations);
  // Never replace a model with a worse record: no evaluation succeeded (the objective is
  // inf), or the resumed file itself would get a higher objective than it holds.
  if (!std::isfinite(s.final_objective)) {
    std::printf("not written: no evaluation of the objective succeeded; %s is unchanged\n", out.c_str());
    return 1;
  }
  if (!resume.empty() && same_file(resume, out) && s.final_objective > resumed_objective) {
    std::printf("not written: the objective %.6f is worse than the %.6f %s holds; it is unchanged\n",
                s.final_objective, resumed_objective, out.c_str());
    return 1;
  }
  m->save(out);
  std::printf("wrote %s\n", out.c_str());
  if (s.interrupted) {
    std::printf("interrupted: continue with  tclvm train --resume %s --out %s --iterations %ld --checkpoint-every %ld\n",
                out.c_str(), out.c_str(), iterations, checkpoint_every);
    return 130;
  }
  return s.objective_failed() ? 1 : 0;
}

}  // namespace tclvm::cli
