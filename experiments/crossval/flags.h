#pragma once
// crossval's flags, read and checked in one place: a bad value stops the run with exit
// code 2 and a line naming the flags and what they accept.
#include <optional>
#include <string>

#include "common/gplvm_method.h"

namespace tclvm::crossval {

struct Flags {
  experiments::GplvmOptions gplvm;  // every trial's model and reconstructions (quiet)
  std::string data;                 // --data (empty: $TCLVM_DATA, else the embedded gait)
  std::string trials = "all";       // --trials, checked against the data once it is loaded
  std::string out_dir;              // --out
  int jobs = 1;                     // worker processes
  bool no_plots = false;
};

// The exit code when the run ends here (--help: 0, a bad flag: 2), else nullopt.
std::optional<int> parse_flags(int argc, char** argv, Flags& flags);

}  // namespace tclvm::crossval
