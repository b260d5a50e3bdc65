#include "motion_input.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mocap/text.h"
#include "util/error.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace tclvm::cli {

po::variables_map parse_options(const Args& args, const po::options_description& options,
                                const po::positional_options_description* positional) {
  po::variables_map vm;
  try {
    po::command_line_parser parser(args);
    parser.options(options);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::ostringstream s;
    s << e.what() << "\naccepted options:\n" << options;
    throw Error(s.str());
  }
  return vm;
}

std::optional<po::variables_map> parse_options_or_help(const Args& args, const po::options_description& options,
                                                       const po::positional_options_description* positional) {
  po::variables_map vm = parse_options(args, options, positional);
  if (!vm.count("help")) return vm;
  std::cout << options << "\n";
  return std::nullopt;
}

std::string extension_of(const fs::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

fs::path skeleton_for_amc(const fs::path& amc, const std::string& asf_flag) {
  if (!asf_flag.empty()) return asf_flag;
  // A missing or unreadable file is said so (not as a file that names no skeleton). The
  // header is in the first lines: read 4 KB (a CR-only file is one long line).
  std::istringstream in(mocap::text::read_head(amc, 4096, "AMC motion"));
  std::string line, named;
  for (int n = 0; n < 20 && std::getline(in, line); ++n) {
    line = line.substr(0, line.find('\r'));  // CRLF, or a file of CR-only line ends
    if (line.rfind("#!OML:ASF", 0) == 0) {
      named = line.substr(9);
      named.erase(0, named.find_first_not_of(" \t"));
      while (!named.empty() && (named.back() == '\r' || named.back() == ' ' || named.back() == '\t')) named.pop_back();
      // Windows paths in CMU headers (F:\VICON\...\rory3.ASF): keep the file name.
      const auto slash = named.find_last_of("/\\");
      if (slash != std::string::npos) named = named.substr(slash + 1);
      if (named.size() > 255) named.clear();  // no file name is that long: not a usable header
      break;
    }
  }
  if (!named.empty()) {
    const fs::path dir = amc.parent_path().empty() ? fs::path(".") : amc.parent_path();
    for (const fs::path& candidate : {dir / named, dir / ".." / named}) {
      std::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal();
    }
  }
  throw Error(amc.string() + ": an AMC file is read against its skeleton; give --asf SKELETON.asf" +
              (named.empty() ? std::string(" (the file names none in a '#!OML:ASF' header)")
                             : " (its header names '" + named + "', not found next to it or in its parent folder)"));
}

std::pair<double, std::string> amc_frame_rate(const fs::path& amc, double fps_flag) {
  if (fps_flag > 0) return {fps_flag, "from --fps"};
  // A folder named for its rate, "<rate>fps": CMU's 30fps/, tclvm generate --fps R's.
  const std::string parent = fs::absolute(amc).parent_path().filename().string();
  if (parent.size() > 3 && parent.compare(parent.size() - 3, 3, "fps") == 0) {
    const std::string number = parent.substr(0, parent.size() - 3);
    char* end = nullptr;
    const double rate = std::strtod(number.c_str(), &end);
    if (end == number.c_str() + number.size() && rate >= 1 && rate <= 10000)
      return {rate, "assumed: in a " + parent + "/ folder; AMC files do not store it, --fps to override"};
  }
  return {120.0, "assumed: the CMU capture rate; AMC files do not store it, --fps to override"};
}

}  // namespace tclvm::cli
