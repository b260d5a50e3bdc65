#pragma once
// Result files of the experiment drivers: one CSV per experiment, rows appended run
// after run, the header written when the file is new.
#include <filesystem>
#include <string>
#include <vector>

namespace tclvm::experiments {

// Appends one row to file (creating its folder); writes `header` first when the file is
// new or empty. tclvm::Error when the file's existing header differs (it would mix
// columns) or when it cannot be written, naming the path. Fields containing commas,
// quotes or newlines are quoted.
void append_csv_row(const std::filesystem::path& file, const std::vector<std::string>& header,
                    const std::vector<std::string>& row);

// A double as the shortest text that reads back to it ("" for none).
std::string csv_number(double v);

}  // namespace tclvm::experiments
