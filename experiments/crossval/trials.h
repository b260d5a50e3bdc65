#pragma once
// The trials of a crossval run: the data and which trials it holds out, and the rows a
// finished trial keeps in DIR/trials/ (so that a rerun redoes none of them).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "crossval/flags.h"
#include "data/dataset.h"

namespace tclvm::crossval {

// The columns of a trial's rows, of crossval.csv and of the check that a kept trial was
// made with this run's data and settings.
extern const std::vector<std::string> kHeader;
// The columns of a trial's per-joint rows (one per method, missing set and removed column:
// that column's RMS error in degrees) and of crossval_joints.csv.
extern const std::vector<std::string> kJointHeader;

struct Plan {
  data::Dataset all;                 // every trial of the data
  std::string source;                // the data's name, in every row
  std::vector<std::size_t> chosen;   // the trials held out (indices into all.trials)
  std::filesystem::path out;         // --out
  std::filesystem::path trial_file(std::size_t k) const;  // out/trials/<trial name>.csv
  std::filesystem::path joints_file(std::size_t k) const;  // out/trials/<trial name>.joints.csv
};

// Loads the data (CMU subject 35's 33 trials or the embedded gait's 12), maps --trials to
// its trials (tclvm::Error for a number the data lacks), makes out/trials/ and prints what
// it will do.
Plan plan_trials(const Flags& flags);

// The chosen trials not yet done. A kept trial made from other data or settings is a
// tclvm::Error naming its file, not a silent mix.
std::vector<std::size_t> trials_to_run(const Plan& plan, const Flags& flags);

// A trial file's rows (after the header), fields split at commas outside quotes.
std::vector<std::vector<std::string>> read_rows(const std::filesystem::path& file);

}  // namespace tclvm::crossval
