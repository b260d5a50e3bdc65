// tclvm train's run (train_fit.h).
#include "train_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "optimise/train.h"
#include "util/error.h"
#include "util/gradient_check.h"

namespace tclvm::cli {

namespace {
bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}
}  // namespace

optimise::Summary fit(model::LatentVariableModel& m, const TrainFlags& f, TrainRanks* ranks) {
  // The objective the optimiser (and the gradient check) sees: the model's, or its sum over the ranks.
  const auto objective = [&](const Eigen::VectorXd& t, Eigen::VectorXd* g) {
    if (!ranks) return m.objective(t, g);
    const double v = ranks->objective(t, g);
    ranks->record_jitters(m);  // so that checkpoints record them
    return v;
  };
  const auto jitter_grew = [&] { return ranks ? ranks->jitter_grew() : m.mapping().likelihood().jitter_grew(); };
  if (f.check_gradients) {
    GradientCheckOptions go;
    go.names = m.param_names();
    const auto r = check_gradient(objective, m.params(), go);
    std::printf("%s\n", r.report(10).c_str());
    if (!r.ok) throw NumericalError("gradient check failed: the analytic gradient disagrees with finite differences");
  }
  optimise::TrainOptions o = f.cfg.train_options(f.out);
  if (ranks) o.objective = [&](const Eigen::VectorXd& t, Eigen::VectorXd& g) { return objective(t, &g); };
  bool warned = false;
  const long fitted_before = m.training.dynamics_fit;  // a resumed, finished run does not fit again
  const long report_every = std::max<long>(1, f.cfg.iterations / 20);
  const optimise::Summary s = optimise::train(m, o, [&](const optimise::Progress& p) {
    if (!warned && jitter_grew()) {
      std::fprintf(stderr, "warning: a Cholesky failed; jitter raised to %g (recorded in the model)\n",
                   m.mapping().likelihood().jitter());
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
  // The fit after the last iteration moves the objective past the last progress line: say so.
  if (m.training.dynamics_fit != fitted_before)
    std::printf("then the dynamics' hyperparameters fitted with X held (%ld evaluations, --dynamics-fit); "
                "the objective below includes it\n", m.training.dynamics_fit);
  return s;
}

int save_result(model::LatentVariableModel& m, const optimise::Summary& s, const TrainFlags& f,
                const TrainStart& start) {
  const long iterations = f.cfg.iterations;
  std::printf("%s\n", s.brief_report().c_str());
  std::printf("iterations: asked for %ld in total, %ld done (%ld of them before this run)\n", iterations,
              s.iterations, start.resumed_iterations);
  // Never replace a model with a worse record: no evaluation succeeded (the objective is
  // inf), or the resumed file itself would get a higher objective than it holds.
  if (!std::isfinite(s.final_objective)) {
    std::printf("not written: no evaluation of the objective succeeded; %s is unchanged\n", f.out.c_str());
    return 1;
  }
  if (!f.resume.empty() && same_file(f.resume, f.out) && s.final_objective > start.resumed_objective) {
    std::printf("not written: the objective %.6f is worse than the %.6f %s holds; it is unchanged\n",
                s.final_objective, start.resumed_objective, f.out.c_str());
    return 1;
  }
  m.save(f.out);
  std::printf("wrote %s\n", f.out.c_str());
  if (s.interrupted) {
    std::printf("interrupted: continue with  tclvm train --resume %s --out %s --iterations %ld --checkpoint-every %ld\n",
                f.out.c_str(), f.out.c_str(), iterations, static_cast<long>(f.cfg.checkpoint_every));
    return 130;
  }
  return s.objective_failed() ? 1 : 0;
}

}  // namespace tclvm::cli
