#include "crossval/workers.h"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

#include "common/csv.h"
#include "common/metrics.h"
#include "common/missing_data_methods.h"
#include "data/missing_data_protocol.h"
#include "mocap/pose59.h"
#include "util/error.h"

namespace fs = std::filesystem;

namespace tclvm::crossval {

namespace {

// The held-out task of trial k: all other trials train, the last third of k is removed.
data::MissingDataProtocol task(const data::Dataset& all, std::size_t k, const std::string& source) {
  data::Dataset training = all;
  training.trials.erase(training.trials.begin() + static_cast<long>(k));
  const data::Trial& test = all.trials[k];
  const long T = test.Y.rows();
  return data::make_missing_data(source, std::move(training), test, T - T / 3 + 1);
}

// Each removed column's RMS error in degrees, per method and missing set (kJointHeader's
// rows), written to `file` whole: where a method loses, joint by joint.
void write_joints(const data::MissingDataProtocol& p, const std::string& source,
                  const std::vector<experiments::Reconstruction>& rs, const fs::path& file) {
  const auto names = mocap::pose59_column_names();
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : rs)
    for (std::size_t s = 0; s < p.missing_sets.size(); ++s) {
      const data::MissingSet& set = p.missing_sets[s];
      for (std::size_t j = 0; j < set.columns.size(); ++j) {
        const data::MissingSet one{set.name, names[set.columns[j]], {set.columns[j]}};
        const double e = experiments::missing_rms_degrees(p, one, r.predicted[s].col(static_cast<Eigen::Index>(j)));
        rows.push_back({source, p.test.name, p.test.activity, r.method, r.reconstruction, set.name,
                        names[set.columns[j]], experiments::csv_number(e)});
      }
    }
  experiments::write_csv(file, kJointHeader, rows);
}

// One trial, in a worker process: nearest neighbour and every GP-LVM reconstruction, its
// rows written to `file` whole (write_csv; its per-joint rows to `joints` first), so that a
// killed worker leaves no partial file for a rerun to take as done.
void run_trial(const data::MissingDataProtocol& p, const std::string& source, const experiments::GplvmOptions& g,
               const fs::path& file, const fs::path& joints) {
  std::vector<experiments::Reconstruction> rs;
  rs.push_back(experiments::nearest_neighbour(p));
  if (g.oracle_latent) rs.push_back(experiments::nearest_neighbour_normalised(p));  // --diagnostics
  for (auto& r : experiments::gplvm(p, g)) rs.push_back(std::move(r));
  write_joints(p, source, rs, joints);
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : rs) {
    const auto e = experiments::score(p, r);
    rows.push_back({source, p.test.name, p.test.activity, std::to_string(p.missing_from + 1), r.method,
                    std::to_string(g.latent_dim), std::to_string(g.inducing), std::to_string(g.iterations),
                    r.reconstruction, r.dynamics, experiments::csv_number(e[0]), experiments::csv_number(e[1]),
                    experiments::csv_number(r.train_seconds), std::to_string(g.dynamics_fit),
                    std::to_string(g.reconstruction_iterations)});
  }
  experiments::write_csv(file, kHeader, rows);
}

// Forks the worker of trial k; the child never returns (exit code 1 after its error).
pid_t start_worker(const Plan& plan, const Flags& f, std::size_t k) {
  const data::MissingDataProtocol p = task(plan.all, k, plan.source);
  std::cout.flush();  // what the parent printed comes before anything the worker prints
  const pid_t pid = fork();
  if (pid < 0) throw Error("crossval: fork failed");
  if (pid > 0) return pid;
  try {
    run_trial(p, plan.source, f.gplvm, plan.trial_file(k), plan.joints_file(k));
    std::_Exit(0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crossval: %s: error: %s\n", plan.all.trials[k].name.c_str(), e.what());
    std::_Exit(1);
  }
}

// The line of a trial that ended: its scores per method (leg/body), or that it failed.
void report_trial(const Plan& plan, std::size_t k, bool ok, std::size_t finished, std::size_t total, double elapsed) {
  const double eta = elapsed / finished * static_cast<double>(total - finished);
  const data::Trial& t = plan.all.trials[k];
  if (!ok) {
    std::printf("[%zu/%zu] %s failed  elapsed %.0f s  ETA %.0f s\n", finished, total, t.name.c_str(), elapsed, eta);
    return;
  }
  std::printf("[%zu/%zu] %-6s %-4s", finished, total, t.name.c_str(), t.activity.c_str());
  for (const auto& r : read_rows(plan.trial_file(k)))
    std::printf("  %s%s%s %.2f/%.2f", r[4] != "gplvm" ? r[4].c_str() : r[8].c_str(), r[9].empty() ? "" : "@", r[9].c_str(),
                std::stod(r[10]), std::stod(r[11]));
  std::printf("  (leg/body)  elapsed %.0f s  ETA %.0f s\n", elapsed, eta);
  std::fflush(stdout);
}

}  // namespace

int run_trials(const Plan& plan, const Flags& f, const std::vector<std::size_t>& todo) {
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  int failures = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < f.jobs) {
      const std::size_t k = todo[next++];
      running[start_worker(plan, f, k)] = k;
    }
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid < 0) break;
    const std::size_t k = running[pid];
    running.erase(pid);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    failures += !ok;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report_trial(plan, k, ok, ++finished, todo.size(), elapsed);
  }
  return failures;
}

}  // namespace tclvm::crossval
