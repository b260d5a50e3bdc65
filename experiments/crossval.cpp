// Every trial held out: for each trial of the data set (CMU subject 35's 33, or the
// embedded generated gait's 12), a model of the published Table 1 configuration trained
// on all the other trials; the right leg and, separately, the upper body removed from the
// last third of the held-out trial; nearest neighbour and every GP-LVM reconstruction on
// each. Per-trial rows in DIR/crossval.csv, a summary (mean, median, wins against nearest
// neighbour per column, walks and runs apart) and a plot. Trials run in parallel worker
// processes (--jobs); a finished trial is kept in DIR/trials/ and never redone, so an
// interrupted run resumes where it stopped.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "compute/make_backend.h"
#include "common/csv.h"
#include "common/driver.h"
#include "common/gplvm_method.h"
#include "common/missing_data_methods.h"
#include "data/cmu35.h"
#include "data/missing_data_protocol.h"
#include "data/training_set.h"
#include "util/error.h"

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace tclvm;

namespace {

const std::vector<std::string> kHeader = {"data", "test_sequence", "activity", "missing_from", "method",
                                          "latent_dim", "inducing", "iterations", "reconstruction", "dynamics",
                                          "leg_rms_deg", "body_rms_deg", "train_seconds",
                                          "dynamics_fit"};

struct Settings {
  experiments::GplvmOptions gplvm;
  std::string source;
};

// The held-out task of trial k: all other trials train, the last third of k is removed.
data::MissingDataProtocol task(const data::Dataset& all, std::size_t k, const std::string& source) {
  data::Dataset training = all;
  training.trials.erase(training.trials.begin() + static_cast<long>(k));
  const data::Trial& test = all.trials[k];
  const long T = test.Y.rows();
  return data::make_missing_data(source, std::move(training), test, T - T / 3 + 1);
}

// One trial, in a worker process: its rows written to `file` (whole, by rename).
void run_trial(const data::MissingDataProtocol& p, const Settings& s, const fs::path& file) {
  std::vector<experiments::Reconstruction> rs;
  rs.push_back(experiments::nearest_neighbour(p));
  for (auto& r : experiments::gplvm(p, s.gplvm)) rs.push_back(std::move(r));
  const fs::path tmp = file.string() + ".tmp";
  fs::remove(tmp);
  for (const auto& r : rs) {
    const auto e = experiments::score(p, r);
    experiments::append_csv_row(
        tmp, kHeader,
        {s.source, p.test.name, p.test.activity, std::to_string(p.missing_from + 1), r.method,
         std::to_string(s.gplvm.latent_dim), std::to_string(s.gplvm.inducing), std::to_string(s.gplvm.iterations),
         r.reconstruction, r.dynamics, experiments::csv_number(e[0]), experiments::csv_number(e[1]),
         experiments::csv_number(r.train_seconds), std::to_string(s.gplvm.dynamics_fit)});
  }
  fs::rename(tmp, file);
}

std::vector<std::vector<std::string>> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) f.emplace_back();
      else f.back() += c;
    }
    rows.push_back(f);
  }
  return rows;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? NAN : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Mean, median and wins against nearest neighbour per method and column, over the
// trials of one activity ("" = all); printed and returned as summary rows.
void summarise(const std::vector<std::vector<std::string>>& rows, const std::string& activity, std::ostream& csv) {
  std::map<std::string, double> nn_leg, nn_body;
  for (const auto& r : rows)
    if (r[4] == "nn") nn_leg[r[1]] = std::stod(r[10]), nn_body[r[1]] = std::stod(r[11]);
  std::map<std::string, std::vector<std::array<double, 4>>> by;  // leg, body, nn leg, nn body
  std::vector<std::string> order;
  for (const auto& r : rows) {
    if (!activity.empty() && r[2] != activity) continue;
    const std::string m = r[4] == "nn" ? "nearest neighbour" : "GP-LVM " + r[8];
    if (!by.count(m)) order.push_back(m);
    by[m].push_back({std::stod(r[10]), std::stod(r[11]), nn_leg[r[1]], nn_body[r[1]]});
  }
  const std::string label = activity.empty() ? "all" : activity + "s";
  for (const auto& m : order) {
    const auto& v = by[m];
    std::vector<double> leg, body;
    double sl = 0, sb = 0, snl = 0, snb = 0;
    int wl = 0, wb = 0, both = 0;
    for (const auto& e : v) {
      leg.push_back(e[0]), body.push_back(e[1]);
      sl += e[0], sb += e[1], snl += e[2], snb += e[3];
      wl += e[0] < e[2], wb += e[1] < e[3], both += e[0] < e[2] && e[1] < e[3];
    }
    const double n = static_cast<double>(v.size());
    const bool nn = m == "nearest neighbour";
    std::printf("%-6s %-22s %3zu  mean %5.2f / %5.2f  median %5.2f / %5.2f", label.c_str(), m.c_str(), v.size(), sl / n,
                sb / n, median(leg), median(body));
    if (!nn)
      std::printf("  vs NN: mean %+5.1f%% / %+5.1f%%, wins %d / %d, both %d of %zu", 100 * (sl / snl - 1),
                  100 * (sb / snb - 1), wl, wb, both, v.size());
    std::printf("\n");
    csv << label << "," << m << "," << v.size() << "," << sl / n << "," << sb / n << "," << median(leg) << ","
        << median(body) << "," << (nn ? "" : std::to_string(wl)) << "," << (nn ? "" : std::to_string(wb)) << ","
        << (nn ? "" : std::to_string(both)) << "\n";
  }
}

int run(int argc, char** argv) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::string out_dir, trials_text = "all", device;
  int jobs = 1;
  bool no_plots = false;
  Settings s;
  po::options_description opts(
      "crossval: every trial held out in turn (the Table 1 task on each trial's last third)\n"
      "usage: crossval [--data DIR] [--trials all|N,N,...] [--latent-dim 3] [--inducing M] [--iterations K]\n"
      "                [--reconstruction-iterations K] [--dynamics-fit K] [--jobs N] [--out DIR]\n"
      "options");
  opts.add_options()("help,h", "print this help")
      ("data", po::value<std::string>(), "CMU subject-35 folder (default $TCLVM_DATA, else the embedded generated gait)")
      ("trials", po::value<std::string>(&trials_text)->default_value("all"),
       "trials to hold out: all, or comma-separated numbers (CMU 35_NN; generated: 1-based index)")
      ("latent-dim", po::value<int>(&s.gplvm.latent_dim)->default_value(3), "latent dimension q")
      ("inducing", po::value<int>(&s.gplvm.inducing)->default_value(100), "inducing points in the mapping and the dynamics")
      ("iterations", po::value<long>(&s.gplvm.iterations)->default_value(1000), "L-BFGS evaluations of training")
      ("reconstruction-iterations", po::value<long>(&s.gplvm.reconstruction_iterations)->default_value(200),
       "L-BFGS evaluations of each reconstruction")
      ("dynamics-fit", po::value<long>(&s.gplvm.dynamics_fit)->default_value(s.gplvm.dynamics_fit),
       "after training, evaluations of the dynamics hyperparameters' fit with X held (0: none)")
      ("device", po::value<std::string>(&device)->default_value(""),
       (std::string(compute::kDeviceFlagHelp) + "; the same for every worker").c_str())
      ("jobs", po::value<int>(&jobs)->default_value(1), "trials trained at the same time (worker processes)")
      ("no-plots", po::bool_switch(&no_plots), "do not run the plot script")
      ("out", po::value<std::string>(&out_dir)->default_value("./out/crossval"), "folder for crossval.csv, trials/ and the plot");
  po::variables_map vm;
  if (auto stop = experiments::parse_driver_flags("crossval", argc, argv, opts, vm)) return *stop;
  if (jobs < 1 || s.gplvm.dynamics_fit < 0 || s.gplvm.iterations < 1 || s.gplvm.reconstruction_iterations < 1 || s.gplvm.inducing < 1 ||
      s.gplvm.latent_dim < 1) {
    std::cerr << "crossval: --jobs, --iterations, --reconstruction-iterations, --inducing and --latent-dim must be >= 1, --dynamics-fit >= 0\n";
    return 2;
  }
  s.gplvm.device = device;
  s.gplvm.progress_every = 0;

  data::TrainingSetOptions every_trial;
  every_trial.cmu_trials = data::cmu35_trials();
  data::TrainingSet set = data::load_training_set(vm.count("data") ? vm["data"].as<std::string>() : "", every_trial);
  const data::Dataset all = std::move(set.data);
  s.source = set.source;
  std::vector<int> numbers = every_trial.cmu_trials;  // how --trials names each trial
  if (!set.cmu_dir) {
    numbers.clear();
    for (std::size_t k = 0; k < all.trials.size(); ++k) numbers.push_back(static_cast<int>(k + 1));
    std::cout << "no --data and no TCLVM_DATA: using the embedded generated gait\n";
  }
  std::vector<std::size_t> chosen;
  if (trials_text == "all") {
    for (std::size_t k = 0; k < all.trials.size(); ++k) chosen.push_back(k);
  } else {
    for (int n : experiments::parse_int_list("trials", trials_text, 1, 1000)) {
      const auto it = std::find(numbers.begin(), numbers.end(), n);
      if (it == numbers.end()) throw Error("--trials: the data has no trial " + std::to_string(n));
      chosen.push_back(static_cast<std::size_t>(it - numbers.begin()));
    }
  }
  const fs::path out = out_dir, dir = out / "trials";
  fs::create_directories(dir);
  std::cout << "data: " << s.source << ", " << all.trials.size() << " trials; holding out " << chosen.size()
            << "; q = " << s.gplvm.latent_dim << ", M = " << s.gplvm.inducing << ", " << s.gplvm.iterations
            << " iterations, " << jobs << " job(s)\n";

  // Finished trials are kept; one made with other settings is an error, not a silent mix.
  std::vector<std::size_t> todo;
  for (std::size_t k : chosen) {
    const fs::path f = dir / (all.trials[k].name + ".csv");
    if (!fs::exists(f)) {
      todo.push_back(k);
      continue;
    }
    const auto rows = read_rows(f);
    if (rows.empty() || rows[0].size() != kHeader.size() || rows[0][0] != s.source ||
        rows[0][5] != std::to_string(s.gplvm.latent_dim) || rows[0][6] != std::to_string(s.gplvm.inducing) ||
        rows[0][7] != std::to_string(s.gplvm.iterations) || rows[0][13] != std::to_string(s.gplvm.dynamics_fit))
      throw Error(f.string() + " was made from other data or settings: choose another --out");
  }
  std::cout << chosen.size() - todo.size() << " trial(s) already done, " << todo.size() << " to run\n" << std::flush;

  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t k = todo[next++];
      const data::MissingDataProtocol p = task(all, k, s.source);
      std::cout.flush();
      const pid_t pid = fork();
      if (pid < 0) throw Error("crossval: fork failed");
      if (pid == 0) {
        try {
          run_trial(p, s, dir / (all.trials[k].name + ".csv"));
          std::_Exit(0);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "crossval: %s: error: %s\n", all.trials[k].name.c_str(), e.what());
          std::_Exit(1);
        }
      }
      running[pid] = k;
    }
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid < 0) break;
    const std::size_t k = running[pid];
    running.erase(pid);
    ++finished;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double eta = el / finished * static_cast<double>(todo.size() - finished);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      ++failures;
      std::printf("[%zu/%zu] %s failed  elapsed %.0f s  ETA %.0f s\n", finished, todo.size(), all.trials[k].name.c_str(),
                  el, eta);
      continue;
    }
    std::printf("[%zu/%zu] %-6s %-4s", finished, todo.size(), all.trials[k].name.c_str(), all.trials[k].activity.c_str());
    for (const auto& r : read_rows(dir / (all.trials[k].name + ".csv")))
      std::printf("  %s%s%s %.2f/%.2f", r[4] == "nn" ? "nn" : r[8].c_str(), r[9].empty() ? "" : "@", r[9].c_str(),
                  std::stod(r[10]), std::stod(r[11]));
    std::printf("  (leg/body)  elapsed %.0f s  ETA %.0f s\n", el, eta);
    std::fflush(stdout);
  }

  // Every chosen trial's rows in one file, written whole.
  std::vector<std::vector<std::string>> rows;
  const fs::path csv = out / "crossval.csv", tmp = out / "crossval.csv.tmp";
  {
    std::ofstream f(tmp);
    for (std::size_t i = 0; i < kHeader.size(); ++i) f << (i ? "," : "") << kHeader[i];
    f << "\n";
    for (std::size_t k : chosen) {
      const fs::path t = dir / (all.trials[k].name + ".csv");
      if (!fs::exists(t)) continue;
      std::ifstream in(t);
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line)) f << line << "\n";
      for (auto& r : read_rows(t)) rows.push_back(std::move(r));
    }
    if (!f) throw Error("cannot write " + tmp.string());
  }
  fs::rename(tmp, csv);
  std::printf("\n(RMS degrees, leg / body; last third of each held-out trial removed)\n");
  std::ofstream summary(out / "crossval_summary.csv");
  summary << "trials,method,n,mean_leg,mean_body,median_leg,median_body,wins_leg,wins_body,wins_both\n";
  for (const std::string a : {"", "walk", "run"}) summarise(rows, a, summary);
  std::cout << "wrote " << csv.string() << " and " << (out / "crossval_summary.csv").string() << "\n";
  if (!no_plots)
    experiments::run_plot_script("plot_crossval.py", {csv.string(), (out / "crossval.png").string()}, out / "crossval.png");
  std::printf("total time %.1f s%s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(),
              failures ? (" (" + std::to_string(failures) + " trial(s) failed, see above)").c_str() : "");
  return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) { return experiments::run_driver("crossval", run, argc, argv); }
