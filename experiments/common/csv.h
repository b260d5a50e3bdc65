#pragma once
// Result files of the experiment drivers: one CSV per experiment. A run starts its file
// anew (begin_csv) unless told to append; rows are then appended one by one, the header
// written when the file is new, so an interrupted run keeps the rows it finished.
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

// The start of a run's result file: without `append` an existing file is removed (its
// rows would otherwise mix with this run's); with it, the rows go after the old ones
// (append_csv_row still refuses a different header). Returns whether a file was removed.
bool begin_csv(const std::filesystem::path& file, bool append);

// A whole result file at once (header, then rows), replacing `file` atomically
// (write_file_atomically): a reader or a rerun never sees part of it. tclvm::Error when a
// row's field count differs from the header's, or the file cannot be written, naming it.
void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows);

// One CSV line of `fields` (no newline), quoted where a field needs it.
std::string csv_line(const std::vector<std::string>& fields);

// A double as the shortest text that reads back to it ("" for none).
std::string csv_number(double v);

}  // namespace tclvm::experiments
