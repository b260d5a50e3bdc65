#include "data/data_source.h"

#include <cstdlib>
#include <system_error>
#include <vector>

#include "util/error.h"

namespace tclvm::data {

namespace fs = std::filesystem;

namespace {
// "" when dir holds 35.asf and 30fps/, else what is missing there.
std::string missing_in(const fs::path& dir) {
  std::error_code ec;
  std::string missing;
  if (!fs::is_regular_file(dir / "35.asf", ec)) missing += (dir / "35.asf").string() + " (the skeleton)";
  if (!fs::is_directory(dir / "30fps", ec))
    missing += std::string(missing.empty() ? "" : ", ") + (dir / "30fps").string() + "/ (the 30 fps trials 35_NN.amc)";
  return missing;
}
}  // namespace

fs::path find_cmu35_dir(const fs::path& given, const std::string& origin) {
  std::error_code ec;
  if (!fs::exists(given, ec))
    throw Error(origin + " " + given.string() + ": no such directory (expected a folder holding 35.asf and 30fps/35_NN.amc, "
                "or one holding cmu35/)");
  if (!fs::is_directory(given, ec))
    throw Error(origin + " " + given.string() + ": not a directory (expected a folder holding 35.asf and 30fps/35_NN.amc)");
  const std::string here = missing_in(given);
  if (here.empty()) return given;
  const std::string below = missing_in(given / "cmu35");
  if (below.empty()) return given / "cmu35";
  throw Error(origin + " " + given.string() + ": no CMU subject-35 data there. Looked for " + (given / "35.asf").string() +
              " and " + (given / "30fps").string() + "/, then " + (given / "cmu35" / "35.asf").string() + " and " +
              (given / "cmu35" / "30fps").string() + "/; missing: " + here + "; " + below);
}

std::optional<fs::path> resolve_cmu35_dir(const std::optional<std::string>& flag_value) {
  if (flag_value && !flag_value->empty()) return find_cmu35_dir(*flag_value, "--data");
  if (const char* env = std::getenv("TCLVM_DATA"); env && *env) return find_cmu35_dir(env, "TCLVM_DATA");
  return std::nullopt;
}

}  // namespace tclvm::data
