#pragma once
// What missing_data prints and writes: the table of RMS errors beside the published
// values, one CSV row per reconstruction, and the trajectories the plot script draws.
#include <filesystem>
#include <string>
#include <vector>

#include "common/missing_data_methods.h"
#include "data/missing_data_protocol.h"

namespace tclvm::missing_data {

// One printed and saved row.
struct Row {
  experiments::Reconstruction r;
  std::vector<double> rms;  // leg, body
};

std::string fixed2(double v);

// Every row names its data, test trial and gap (1-based first removed frame), so rows of
// different runs cannot be mistaken for each other even when appended.
void append_row(const std::filesystem::path& csv, const data::MissingDataProtocol& p, const Row& row);

// The table (published values beside the rows only in the paper's setting) and, with
// several seeds, each q's mean, spread and range.
void print_table(const std::vector<Row>& rows, bool paper_setting, int seeds);

// Long-format trajectories for the plot script: one line per (set, column, test frame),
// true value and each method's prediction (raw units, radians for the angles; empty
// where the frame is complete).
void write_trajectories(const std::filesystem::path& file, const data::MissingDataProtocol& p,
                        const std::vector<const experiments::Reconstruction*>& methods,
                        const std::vector<std::string>& labels);

}  // namespace tclvm::missing_data
