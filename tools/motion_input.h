#pragma once
// Shared by the subcommands: option parsing with errors that list what is accepted (and
// --help), and how an AMC file finds its skeleton and frame rate.
#include <boost/program_options.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "commands.h"

namespace tclvm::cli {

// Parses args; an unknown flag, a missing value or a bad value throws tclvm::Error with
// the message and the full option list.
boost::program_options::variables_map parse_options(
    const Args& args, const boost::program_options::options_description& options,
    const boost::program_options::positional_options_description* positional = nullptr);

// parse_options, and --help: prints the usage and returns nullopt, for the command to
// return 0 (each subcommand's --help, said once).
std::optional<boost::program_options::variables_map> parse_options_or_help(
    const Args& args, const boost::program_options::options_description& options,
    const boost::program_options::positional_options_description* positional = nullptr);

// Lower-case extension with the dot (".amc"), "" when none.
std::string extension_of(const std::filesystem::path& file);

// The skeleton an AMC file is read against: `asf_flag` when given; else the ASF its
// "#!OML:ASF name" header names, looked up next to the AMC and in its parent folder (the
// CMU layout: 35.asf beside 30fps/). tclvm::Error asking for --asf when neither works.
std::filesystem::path skeleton_for_amc(const std::filesystem::path& amc, const std::string& asf_flag);

// AMC files do not store their frame rate: `fps_flag` when > 0, else R for a file in a
// folder named "<R>fps" (the CMU layout's 30fps/, tclvm generate --fps R's), else 120 (the
// CMU capture rate). The string says which rule applied.
std::pair<double, std::string> amc_frame_rate(const std::filesystem::path& amc, double fps_flag);

}  // namespace tclvm::cli
