// tclvm export --asf A --amc M --bvh OUT: an Acclaim motion as BVH (Blender, MotionBuilder...).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "flag_checks.h"
#include "mocap/bvh.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "mocap/text.h"
#include "motion_input.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::cli {

int run_export(const Args& args) {
  po::options_description opts("tclvm export --asf A --amc M --bvh OUT: write an ASF/AMC motion as BVH");
  std::string asf, amc, bvh;
  double scale = 1.0, fps = 0;
  opts.add_options()("help,h", "this help")
      ("asf", po::value(&asf), "skeleton (.asf); default: the ASF the AMC's header names, next to it or one folder up")
      ("amc", po::value(&amc), "motion (.amc), required")
      ("bvh", po::value(&bvh), "BVH file to write, required")
      ("scale", po::value(&scale)->default_value(1.0), "multiply every length (0.056444: CMU ASF units to metres)")
      ("fps", po::value(&fps)->default_value(0), "frame rate for the BVH Frame Time (default: R in a folder named Rfps/, e.g. 30fps/, else 120)");
  const auto vm = parse_options_or_help(args, opts);
  if (!vm) return 0;  // --help
  if (amc.empty()) throw Error("--amc is required (the motion to export)");
  if (bvh.empty()) throw Error("--bvh is required (the file to write)");
  if (!(scale > 0) || !std::isfinite(scale)) throw Error("--scale " + mocap::text::format_double(scale) + ": must be > 0 (and finite)");
  check_fps_flag(fps);
  const auto asf_path = skeleton_for_amc(amc, asf);
  const mocap::Skeleton s = mocap::read_asf(asf_path);
  mocap::Motion m = mocap::read_amc(amc, s);
  m.frames_per_second = amc_frame_rate(amc, fps).first;
  const mocap::Bvh out = mocap::motion_to_bvh(s, m, scale);
  mocap::write_bvh(bvh, out);
  long end_sites = 0;
  for (const auto& j : out.joints) end_sites += j.end_site ? 1 : 0;
  std::printf("wrote %s: %ld joints (+%ld End Sites), %d channels, %ld frames at %g fps\n", bvh.c_str(),
              long(out.joints.size()) - end_sites, end_sites, out.channel_count(), long(out.frames.rows()),
              m.frames_per_second);
  return 0;
}

}  // namespace tclvm::cli
