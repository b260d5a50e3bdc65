// Every trial held out: for each trial of the data set (CMU subject 35's 33, or the
// embedded generated gait's 12), a model of the published Table 1 configuration trained
// on all the other trials; the right leg and, separately, the upper body removed from the
// last third of the held-out trial; nearest neighbour and every GP-LVM reconstruction on
// each. Per-trial rows in DIR/crossval.csv, a summary (mean, median, wins against nearest
// neighbour per column, walks and runs apart) and a plot. Trials run in parallel worker
// processes (--jobs); a finished trial is kept in DIR/trials/ and never redone, so an
// interrupted run resumes where it stopped.
// The steps live in crossval/: flags, trials (the data, the plan, the kept trials),
// workers (the processes that run them), report (crossval.csv and the summary).
#include <chrono>
#include <cstdio>
#include <string>

#include "common/driver.h"
#include "crossval/flags.h"
#include "crossval/report.h"
#include "crossval/trials.h"
#include "crossval/workers.h"

namespace tclvm::crossval {
namespace {

int run(int argc, char** argv) {
  const auto wall0 = std::chrono::steady_clock::now();
  Flags f;
  if (auto stop = parse_flags(argc, argv, f)) return *stop;
  const Plan plan = plan_trials(f);
  const int failures = run_trials(plan, f, trials_to_run(plan, f));
  write_summary(merge_trials(plan), plan.out);
  const std::string csv = (plan.out / "crossval.csv").string(), png = (plan.out / "crossval.png").string();
  if (!f.no_plots) experiments::run_plot_script("plot_crossval.py", {csv, png}, png);
  std::printf("total time %.1f s%s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(),
              failures ? (" (" + std::to_string(failures) + " trial(s) failed, see above)").c_str() : "");
  return failures ? 1 : 0;
}

}  // namespace
}  // namespace tclvm::crossval

int main(int argc, char** argv) { return tclvm::experiments::run_driver("crossval", tclvm::crossval::run, argc, argv); }
