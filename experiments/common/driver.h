#pragma once
// What every experiment driver needs besides its method: list flags and its plot script.
#include <boost/program_options.hpp>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "infer/procedure.h"

namespace tclvm::experiments {

// Parses a driver's flags into vm. Returns the exit code when the driver is to stop
// (0 after --help, 2 after a bad flag, printed with the options), else nothing.
std::optional<int> parse_driver_flags(const std::string& driver, int argc, const char* const* argv,
                                      const boost::program_options::options_description& opts,
                                      boost::program_options::variables_map& vm);

// A driver's main(): run(argc, argv)'s exit code, or 1 after "<driver>: error: <what>" on
// stderr for an exception it threw.
int run_driver(const std::string& driver, int (*run)(int, char**), int argc, char** argv);

// "3,4,5" -> {3, 4, 5}; "1-4,7" -> {1, 2, 3, 4, 7} (a range A-B, A <= B, both ends in); throws
// naming --flag, the text and the accepted range. lo >= 0 (a '-' after a digit is a range).
std::vector<int> parse_int_list(const std::string& flag, const std::string& text, int lo, int hi);

// --reconstruction's comma-separated list of procedures ("authors,per-frame", "all") into
// procedures; the message naming the flag, the item and the accepted names when it is bad.
std::optional<std::string> parse_procedure_list(const std::string& text, std::set<infer::Procedure>& procedures);

// experiments/NAME in the source tree: $TCLVM_SOURCE_DIR, the working directory, or
// above the executable (<source>/<build>/experiments/<driver>); empty when not found.
std::filesystem::path experiments_script(const std::string& name);

// Runs `python3 experiments/<script>` with `args` (each quoted; the script re-runs itself
// under an interpreter with numpy and matplotlib, tools/numpy_python.py), printing the PNG
// it made, or the command to make it when it could not.
void run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::filesystem::path& png);

}  // namespace tclvm::experiments
