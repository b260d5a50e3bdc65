#include "optimise/lbfgs.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "optimise/lbfgs_eigen.h"
#include "optimise/lbfgs_nlopt.h"
#include "util/error.h"

namespace tclvm::optimise {

void LbfgsOptions::validate() const {
  auto bad = [](const std::string& field, const std::string& value, const std::string& accepted) {
    throw Error("LbfgsOptions." + field + " = " + value + ": must be " + accepted);
  };
  if (max_iterations < 1) bad("max_iterations", std::to_string(max_iterations), ">= 1");
  for (auto [name, v] : {std::pair{"ftol_rel", ftol_rel}, {"ftol_abs", ftol_abs}, {"xtol_rel", xtol_rel}})
    if (!(v >= 0) || !std::isfinite(v)) bad(name, std::to_string(v), "finite and >= 0 (0 switches it off)");
  if (memory < 1 || memory > 1000) bad("memory", std::to_string(memory), "in [1, 1000]");
  if (!(objective_scale > 0) || !std::isfinite(objective_scale))
    bad("objective_scale", std::to_string(objective_scale), "finite and > 0");
  if (max_rejected_steps < 0) bad("max_rejected_steps", std::to_string(max_rejected_steps), ">= 0");
  if (segment_length < 0) bad("segment_length", std::to_string(segment_length), ">= 0 (0: no restarts)");
  if (checkpoint_every < 0) bad("checkpoint_every", std::to_string(checkpoint_every), ">= 0 (0: never)");
  if (checkpoint_every > 0 && segment_length > 0 && checkpoint_every % segment_length != 0)
    bad("checkpoint_every", std::to_string(checkpoint_every),
        "a multiple of segment_length (" + std::to_string(segment_length) +
            ") so that every checkpoint falls on a segment boundary");
  if (checkpoint_every > 0 && segment_length == 0)
    bad("segment_length", "0", "> 0 when checkpoint_every > 0 (checkpoints sit on segment boundaries)");
}

LbfgsEngine parse_lbfgs_engine(const std::string& text, const std::string& where) {
  return parse_name(kLbfgsEngineNames, text, where);
}

std::string to_string(LbfgsEngine engine) { return name_of(kLbfgsEngineNames, engine); }

LbfgsEngine resolve_engine(LbfgsEngine engine, Eigen::Index n) {
  if (engine != LbfgsEngine::Auto) return engine;
  return n > kMaxLbfgsParameters ? LbfgsEngine::Eigen : LbfgsEngine::Nlopt;
}

std::string Summary::brief_report() const {
  std::ostringstream s;
  s.precision(10);
  s << termination << ": " << message << "; " << iterations << " iterations in " << segments
    << " segment(s)";
  if (restarts > 0) s << " (" << restarts << " restart(s) after a line-search failure)";
  if (rejected_steps > 0) s << ", " << rejected_steps << " rejected trial point(s)";
  s << ", " << seconds << " s; objective " << initial_objective << " -> "
    << final_objective;
  return s.str();
}

Summary minimise_lbfgs(const Function& f, Eigen::VectorXd& x, const LbfgsOptions& options,
                       const Callbacks& callbacks, long start_iteration) {
  options.validate();
  if (x.size() == 0) throw Error("minimise_lbfgs: empty parameter vector");
  const LbfgsEngine engine = resolve_engine(options.engine, x.size());
  const bool nlopt = engine == LbfgsEngine::Nlopt;
  if (nlopt && x.size() > kMaxLbfgsParameters)
    throw Error("minimise_lbfgs: " + std::to_string(x.size()) + " parameters exceed the " +
                std::to_string(kMaxLbfgsParameters) +
                " that NLopt's L-BFGS (Luksan's PLIS) can take: its restart counter, 999 times the parameter count, "
                "is an int and overflows, and the run then stops with FAILURE after its first evaluation (a GP-LVM "
                "with q = 3 passes it at about N = 716,500 rows; splitting the rows over MPI ranks does not help: rank 0's "
                "optimiser holds every latent point); the own engine (LbfgsEngine::Eigen, --optimiser eigen or auto) has no "
                "such limit");
  if (nlopt && options.max_iterations > std::numeric_limits<int>::max())
    throw Error("minimise_lbfgs: max_iterations " + std::to_string(options.max_iterations) +
                " exceeds NLopt's limit of " + std::to_string(std::numeric_limits<int>::max()) + " evaluations");
  if (start_iteration < 0) throw Error("minimise_lbfgs: start_iteration < 0");
  Summary summary = detail::drive(f, x, options, callbacks, start_iteration,
                                  engine == LbfgsEngine::Eigen ? detail::eigen_segments(options)
                                                               : detail::nlopt_segments(options));
  summary.engine = engine;
  if (options.engine == LbfgsEngine::Auto && engine == LbfgsEngine::Eigen)
    summary.message += "; L-BFGS by the own engine (eigen): " + std::to_string(x.size()) +
                       " parameters are more than NLopt's " + std::to_string(kMaxLbfgsParameters);
  return summary;
}

}  // namespace tclvm::optimise
