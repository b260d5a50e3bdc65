#pragma once
// What crossval writes at the end: every chosen trial's rows in DIR/crossval.csv, and the
// summary (mean, median, wins against nearest neighbour per column; all trials, walks and
// runs apart), printed and in DIR/crossval_summary.csv.
#include <filesystem>
#include <string>
#include <vector>

#include "crossval/trials.h"

namespace tclvm::crossval {

// The chosen trials' kept rows, in --trials order, joined into out/crossval.csv and their
// per-joint rows into out/crossval_joints.csv (each written whole, by rename); a trial that
// failed has no file and no rows. Returns the rows of crossval.csv.
std::vector<std::vector<std::string>> merge_trials(const Plan& plan);

// The summary of `rows`, printed and written to out/crossval_summary.csv.
void write_summary(const std::vector<std::vector<std::string>>& rows, const std::filesystem::path& out);

}  // namespace tclvm::crossval
