// The inducing-point sweep: the published Table 1 model at q = 3 (by default) trained with
// M inducing points for each M of a list, scored on the missing-data task (leg and body
// RMS error, for each reconstruction of --reconstruction: by default the authors' procedure,
// as Table 1, and per frame), with training time and time per evaluation, in
// DIR/inducing_sweep.csv and one plot. The paper notes that M has no automatic choice
// and needs a validation set: --select-m holds out training walks, runs the same task on
// them (their second halves removed) with models trained on the rest, and picks the M of
// the lowest validation error, before any test error is looked at.
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "compute/make_backend.h"
#include "common/csv.h"
#include "common/gplvm_method.h"
#include "common/missing_data_methods.h"
#include "common/validation.h"
#include "data/data_source.h"
#include "data/generated.h"
#include "data/missing_data_protocol.h"
#include "common/driver.h"
#include "util/error.h"

namespace po = boost::program_options;
using namespace tclvm;

namespace {

struct Score {
  double leg = 0, body = 0;
  double mean() const { return 0.5 * (leg + body); }
};

struct Flags {
  std::string list = "25,50,100,200,400,800", out_dir, device, select_by = "authors", reconstruction = "authors,per-frame";
  std::optional<std::string> data_dir;
  int q = 3, validation = 3;
  unsigned seed = 1;
  long iterations = 1000, recon_iterations = 200;
  bool select_m = false, no_plots = false;
  std::vector<int> Ms;                      // --inducing-list
  std::set<infer::Procedure> procedures;    // --reconstruction
  infer::Procedure select_procedure = infer::Procedure::Authors;  // --select-by
};

// The exit code when the run stops here (--help: 0, a bad flag: 2, said on stderr), else nullopt.
std::optional<int> parse_flags(int argc, char** argv, Flags& f) {
  po::options_description opts(
      "inducing_sweep: the missing-data task against the number of inducing points M\n"
      "usage: inducing_sweep [--inducing-list 25,50,100,200,400,800] [--latent-dim 3] [--iterations K]\n"
      "                      [--reconstruction authors,per-frame,sequence|all]\n"
      "                      [--select-m [--validation-trials 3] [--select-by authors|per-frame|sequence]] [--data DIR] [--out DIR]\n"
      "options");
  opts.add_options()("help,h", "print this help")
      ("inducing-list", po::value<std::string>(&f.list)->default_value(f.list), "the M values (comma-separated)")
      ("latent-dim", po::value<int>(&f.q)->default_value(3), "latent dimension q")
      ("iterations", po::value<long>(&f.iterations)->default_value(1000), "L-BFGS evaluations of training per M")
      ("reconstruction-iterations", po::value<long>(&f.recon_iterations)->default_value(200),
       "L-BFGS evaluations per frame (per-frame) or per trajectory (authors, sequence)")
      ("reconstruction", po::value<std::string>(&f.reconstruction)->default_value(f.reconstruction),
       "GP-LVM reconstructions, comma-separated: authors (the published procedure, as Table 1) | per-frame | sequence | all")
      ("seed", po::value<unsigned>(&f.seed)->default_value(1), "seed of the MLP back-constraint's random hidden layer")
      ("device", po::value<std::string>(&f.device)->default_value(""), compute::kDeviceFlagHelp)
      ("select-m", po::bool_switch(&f.select_m), "pick M by the error on held-out training walks (trained without them)")
      ("validation-trials", po::value<int>(&f.validation)->default_value(3), "how many of the training set's last walks --select-m holds out")
      ("select-by", po::value<std::string>(&f.select_by)->default_value(f.select_by), "the reconstruction whose validation error picks M (one of --reconstruction): authors | per-frame | sequence")
      ("data", po::value<std::string>(), "CMU subject-35 folder; default $TCLVM_DATA, else the embedded generated gait")
      ("no-plots", po::bool_switch(&f.no_plots), "do not run the plot script")
      ("out", po::value<std::string>(&f.out_dir)->default_value("./out"), "folder for inducing_sweep.csv (rows are appended) and the plot");
  po::variables_map vm;
  if (auto stop = experiments::parse_driver_flags("inducing_sweep", argc, argv, opts, vm)) return *stop;
  if (vm.count("data")) f.data_dir = vm["data"].as<std::string>();
  try {
    f.Ms = experiments::parse_int_list("inducing-list", f.list, 1, 100000);
  } catch (const Error& e) {
    std::cerr << "inducing_sweep: " << e.what() << "\n";
    return 2;
  }
  if (auto bad = experiments::parse_procedure_list(f.reconstruction, f.procedures)) {
    std::cerr << "inducing_sweep: " << *bad << "\n";
    return 2;
  }
  const auto select_procedure = infer::find_procedure(f.select_by);
  if (!select_procedure || !f.procedures.count(*select_procedure)) {
    std::cerr << "inducing_sweep: --select-by " << f.select_by << ": accepted values are those of --reconstruction ("
              << f.reconstruction << ")\n";
    return 2;
  }
  f.select_procedure = *select_procedure;
  if (f.q < 1 || f.iterations < 1 || f.recon_iterations < 1 || f.validation < 1) {
    std::cerr << "inducing_sweep: --latent-dim, --iterations, --reconstruction-iterations and --validation-trials must be >= 1\n";
    return 2;
  }
  return std::nullopt;
}

// The published Table 1 model with M inducing points, as the flags ask.
experiments::GplvmOptions options_for(const Flags& f, int M) {
  experiments::GplvmOptions o;
  o.latent_dim = f.q;
  o.inducing = M;
  o.iterations = f.iterations;
  o.seed = f.seed;
  o.device = f.device;
  o.reconstruction_iterations = f.recon_iterations;
  o.authors = f.procedures.count(infer::Procedure::Authors) > 0;
  o.per_frame = f.procedures.count(infer::Procedure::PerFrame) > 0;
  o.sequence = f.procedures.count(infer::Procedure::Sequence) > 0;
  o.progress_every = 100;
  o.log = &std::cout;
  return o;
}

// One CSV row per (split, M, reconstruction), appended to DIR/inducing_sweep.csv.
void write_row(const std::filesystem::path& csv, const Flags& f, const std::string& split, int M, const std::string& recon,
               Score s, const experiments::TrainedGplvm& model) {
  static const std::vector<std::string> header = {"split", "latent_dim", "inducing", "reconstruction", "leg_rms_deg",
                                                  "body_rms_deg", "train_seconds", "seconds_per_evaluation", "seed",
                                                  "iterations"};
  experiments::append_csv_row(
      csv, header,
      {split, std::to_string(f.q), std::to_string(M), recon, experiments::csv_number(s.leg), experiments::csv_number(s.body),
       experiments::csv_number(model.train_seconds()),
       experiments::csv_number(model.train_seconds() / std::max<long>(model.evaluations(), 1)), std::to_string(f.seed),
       std::to_string(f.iterations)});
}

// --select-m: for each M a model trained without the held-out walks, scored on them (each
// reconstruction's mean over the walks); the M of the lowest mean of leg and body error of
// the --select-by reconstruction, chosen before any test error is looked at.
int select_m(const data::MissingDataProtocol& p, const Flags& f, const std::filesystem::path& csv) {
  const auto tasks = experiments::validation_tasks(p, f.validation);
  std::cout << "validation: " << tasks.size() << " held-out walks (";
  for (std::size_t i = 0; i < tasks.size(); ++i) std::cout << (i ? ", " : "") << tasks[i].test.name;
  std::cout << "), second half of each removed; models trained on the other " << tasks[0].training.trials.size()
            << " trials\n";
  double best = INFINITY;
  int selected = f.Ms.front();
  for (int M : f.Ms) {
    std::cout << "validation M=" << M << "\n" << std::flush;
    const experiments::TrainedGplvm model(tasks[0], options_for(f, M));
    std::map<std::string, Score> scores;  // by reconstruction
    for (const auto& t : tasks)
      for (const auto& r : model.reconstruct(t)) {
        const auto e = experiments::score(t, r);
        Score& s = scores[r.reconstruction];
        s.leg += e[0] / tasks.size(), s.body += e[1] / tasks.size();
      }
    std::printf("validation M=%-4d", M);
    for (const auto& [recon, s] : scores) {
      write_row(csv, f, "validation", M, recon, s, model);
      std::printf(" %s leg %.2f body %.2f |", recon.c_str(), s.leg, s.body);
    }
    std::printf(" train %.1f s\n", model.train_seconds());
    const double v = scores.at(infer::to_string(f.select_procedure)).mean();
    if (v < best) best = v, selected = M;
  }
  std::printf("selected M = %d (lowest mean of leg and body validation error, %s reconstruction)\n", selected,
              f.select_by.c_str());
  return selected;
}

struct Line {
  int M;
  std::string recon;
  Score s;
  double train, per_eval;
};

// Every M on the protocol's test trial: one line per reconstruction.
std::vector<Line> test_sweep(const data::MissingDataProtocol& p, const Flags& f, const std::filesystem::path& csv) {
  std::vector<Line> lines;
  for (int M : f.Ms) {
    std::cout << "test M=" << M << "\n" << std::flush;
    const experiments::TrainedGplvm model(p, options_for(f, M));
    for (const auto& r : model.reconstruct(p)) {
      const auto e = experiments::score(p, r);
      const Score s{e[0], e[1]};
      write_row(csv, f, "test", M, r.reconstruction, s, model);
      lines.push_back({M, r.reconstruction, s, model.train_seconds(), model.train_seconds() / std::max<long>(model.evaluations(), 1)});
    }
  }
  return lines;
}

void print_table(const std::vector<Line>& lines, std::optional<int> selected, const data::MissingDataProtocol& p,
                 const Flags& f) {
  std::printf("\n%-5s %-9s %7s %7s %9s %9s\n", "M", "recon", "leg", "body", "train s", "s/eval");
  for (const auto& l : lines)
    std::printf("%-5d %-9s %7.2f %7.2f %9.1f %9.4f%s\n", l.M, l.recon.c_str(), l.s.leg, l.s.body, l.train, l.per_eval,
                selected && *selected == l.M ? "   <- selected by validation" : "");
  std::printf("(test %s; RMS degrees; q = %d, %ld iterations)\n", p.test.name.c_str(), f.q, f.iterations);
}

int run(int argc, char** argv) {
  const auto wall0 = std::chrono::steady_clock::now();
  Flags f;
  if (auto stop = parse_flags(argc, argv, f)) return *stop;
  const auto cmu = data::resolve_cmu35_dir(f.data_dir);
  const data::MissingDataProtocol p = cmu ? data::cmu35_missing_data(*cmu) : data::generated_missing_data();
  if (!cmu) std::cout << "no --data and no TCLVM_DATA: using the embedded generated gait (pass --data DIR for the CMU files)\n";
  std::cout << "data: " << p.source << "; training " << p.training.frame_count() << " frames, test " << p.test.name << "\n";
  for (int M : f.Ms)
    if (M > p.training.frame_count())
      throw Error("--inducing-list: M = " + std::to_string(M) + " exceeds the " + std::to_string(p.training.frame_count()) +
                  " training frames");

  const std::filesystem::path out = f.out_dir, csv = out / "inducing_sweep.csv";
  std::optional<int> selected;
  if (f.select_m) selected = select_m(p, f, csv);
  print_table(test_sweep(p, f, csv), selected, p, f);
  std::cout << "wrote " << csv.string() << "\n";
  if (!f.no_plots)
    experiments::run_plot_script("plot_inducing_sweep.py", {csv.string(), (out / "inducing_sweep.png").string()},
                                 out / "inducing_sweep.png");
  std::printf("total time %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return experiments::run_driver("inducing_sweep", run, argc, argv); }
