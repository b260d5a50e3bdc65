#pragma once
// Where a command finds CMU subject-35 files: the `--data DIR` flag, else the TCLVM_DATA
// environment variable, else nothing (the command then uses the embedded generated gait).
// DIR may be the cmu35 folder itself (holding 35.asf and 30fps/) or a folder that holds
// cmu35/ (e.g. ../shared/data).
#include <filesystem>
#include <optional>
#include <string>

namespace tclvm::data {

// The cmu35 folder found from `given`: given itself when it holds 35.asf and 30fps/,
// else given/cmu35 when that does. tclvm::Error naming `origin` (e.g. "--data" or
// "TCLVM_DATA") and listing every path looked for, and which of them is missing.
std::filesystem::path find_cmu35_dir(const std::filesystem::path& given, const std::string& origin);

// flag_value (non-empty) -> find_cmu35_dir(flag, "--data"); else $TCLVM_DATA (non-empty)
// -> find_cmu35_dir(env, "TCLVM_DATA"); else nullopt (use the embedded default).
std::optional<std::filesystem::path> resolve_cmu35_dir(const std::optional<std::string>& flag_value);

}  // namespace tclvm::data
