#pragma once
// missing_data's flags, read and checked in one place: a bad value stops the run with exit
// code 2 and a line naming the flag and what is accepted.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "infer/dynamics_choice.h"
#include "infer/procedure.h"

namespace tclvm::missing_data {

struct Flags {
  std::string method, out_dir, device;
  std::string data;                    // --data (empty: $TCLVM_DATA, else the generated gait)
  std::vector<int> latent_dims;        // --latent-dims
  std::set<infer::Procedure> procedures;  // --reconstruction: authors, per-frame, sequence
  int test_sequence = 29, inducing = 0, seeds = 1, point_starts = 1;
  bool metric_weights = false;  // GplvmOptions::metric_weights (rows authors-w, ...)
  bool learn_scales = false;    // GplvmOptions::learn_scales (rows authors-s, ...)
  bool dynamics_starts = false; // GplvmOptions::dynamics_starts (rows authors-d, ...)
  bool per_activity_inducing = false;  // GplvmOptions::per_activity_inducing (rows authors-a, ...)
  // GplvmOptions::dynamics_choice (validation: rows authors-v, ...)
  infer::DynamicsCriterion dynamics_choice = infer::DynamicsCriterion::Evidence;
  bool test_sequence_given = false, missing_from_given = false;
  unsigned seed = 1;
  long missing_from = 63, iterations = 1000, reconstruction_iterations = 200;
  bool no_plots = false, append = false;
  bool run_nn() const { return method == "nn" || method == "all"; }
  bool run_gplvm() const { return method == "gplvm" || method == "all"; }
};

// The exit code when the run ends here (--help: 0, a bad flag: 2), else nullopt.
std::optional<int> parse_flags(int argc, char** argv, Flags& flags);

}  // namespace tclvm::missing_data
