// tclvm view MOTION.bvh|.amc [MOTION2] --out page.html: one self-contained HTML page that
// plays the motion(s) as animated skeletons side by side (a simulation, a reconstruction,
// a CMU trial), opened from the file with no server and no network.
#include <cstdio>
#include <iostream>

#include "animation_input.h"
#include "commands.h"
#include "flag_checks.h"
#include "motion_input.h"
#include "util/error.h"
#include "util/safe_file.h"
#include "web_page.h"

namespace po = boost::program_options;

namespace tclvm::cli {

namespace {
constexpr std::size_t kLargePageBytes = 64u << 20;  // above this, view says the page may not load
}  // namespace

int run_view(const Args& args) {
  po::options_description opts(
      "tclvm view MOTION.bvh|.amc [MOTION2.bvh|.amc] --out page.html: animated skeletons in a browser page");
  std::vector<std::string> motions;
  std::string out, asf;
  double fps = 0;
  opts.add_options()("help,h", "this help")
      ("motion", po::value(&motions), "motion file (.bvh or .amc), one or two (also positional)")
      ("out", po::value(&out), "HTML page to write, required")
      ("asf", po::value(&asf), "skeleton of the AMC motions (default: the ASF each AMC's header names)")
      ("fps", po::value(&fps)->default_value(0), "frame rate (default: the BVH's Frame Time; AMC: R in a folder "
                                                 "named Rfps/, e.g. 30fps/, else 120)");
  po::positional_options_description pos;
  pos.add("motion", -1);
  const auto vm = parse_options_or_help(args, opts, &pos);
  if (!vm) return 0;  // --help
  if (motions.empty()) throw Error("a motion file is required (tclvm view MOTION.bvh --out page.html)");
  if (motions.size() > 2) throw Error("at most two motions side by side, got " + std::to_string(motions.size()));
  if (out.empty()) throw Error("--out is required (the HTML page to write)");
  check_fps_flag(fps);
  std::string list = "[";
  std::string title;
  for (std::size_t i = 0; i < motions.size(); ++i) {
    list += (i ? "," : "") + animation_from_file(motions[i], asf, fps);
    title += (i ? " | " : "") + std::filesystem::path(motions[i]).filename().string();
  }
  const std::string data = JsonObject().add("page", json_string("view")).add("motions", list + "]").str();
  const std::string page = web_page("page.html", "tclvm view: " + title,
                                    {"skeleton_view.js", "player.js", "view.js"}, data);
  write_file_atomically(out, page, "HTML page");
  std::printf("wrote %s (%zu motion%s, %.0f kB): open it in a browser\n", out.c_str(), motions.size(),
              motions.size() > 1 ? "s side by side" : "", page.size() / 1024.0);
  // Every frame's joint positions are in the page: an hour of 120 fps capture made 400 MB,
  // which browsers load slowly or not at all.
  if (page.size() > kLargePageBytes)
    std::fprintf(stderr,
                 "note: the page is %.0f MB; a browser may load it slowly or not at all (fewer frames: an AMC thins with tclvm resample "
                 "--amc IN --every N --out OUT)\n",
                 page.size() / (1024.0 * 1024.0));
  return 0;
}

}  // namespace tclvm::cli
