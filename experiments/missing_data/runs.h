#pragma once
// The steps of a missing_data run: the protocol the flags ask for, the reconstructions of
// each method (every one scored and appended to the CSV as it finishes), the plots.
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "common/missing_data_methods.h"
#include "data/missing_data_protocol.h"
#include "missing_data/flags.h"
#include "missing_data/report.h"

namespace tclvm::missing_data {

// CMU-35 (--data, else $TCLVM_DATA) or the generated gait; prints what it holds.
// paper_setting: the published values apply (CMU test 29, parts removed from frame 63).
data::MissingDataProtocol load_protocol(const Flags& flags, bool& paper_setting);

struct Results {
  std::vector<Row> rows;
  std::optional<experiments::Reconstruction> nn;
  std::map<int, std::vector<experiments::Reconstruction>> first_seed;  // per q, for the plots
};

Results run_methods(const data::MissingDataProtocol& p, const Flags& flags, const std::filesystem::path& csv);

// Per q, the trajectories CSV and (unless --no-plots) its plot.
void write_plots(const data::MissingDataProtocol& p, const Results& results, const std::filesystem::path& out,
                 bool no_plots);

}  // namespace tclvm::missing_data
