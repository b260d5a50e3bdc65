// tclvm resample --amc IN --every N --out OUT: keep every Nth frame of an AMC file and
// renumber from 1 (how CMU's 30 fps trials are made from the 120 fps captures).
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "mocap/motion.h"
#include "mocap/skeleton.h"
#include "motion_input.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::cli {

int run_resample(const Args& args) {
  po::options_description opts("tclvm resample --amc IN --every N --out OUT: keep every Nth frame, renumbered from 1");
  std::string asf, amc, out;
  long every = 0, first = 1;
  opts.add_options()("help,h", "this help")
      ("asf", po::value(&asf), "skeleton (.asf); default: the ASF the AMC's header names, next to it or one folder up")
      ("amc", po::value(&amc), "motion to read (.amc), required")
      ("every", po::value(&every), "keep every Nth frame (N >= 1), required; CMU's 30fps/ folder: 4")
      ("first", po::value(&first)->default_value(1), "1-based position of the first frame kept")
      ("out,o", po::value(&out), "AMC file to write, required");
  const auto vm = parse_options_or_help(args, opts);
  if (!vm) return 0;  // --help
  if (amc.empty()) throw Error("--amc is required (the motion to resample)");
  if (out.empty()) throw Error("--out is required (the AMC file to write)");
  if (!vm->count("every")) throw Error("--every is required (keep every Nth frame, N >= 1)");
  if (every < 1) throw Error("--every " + std::to_string(every) + ": must be >= 1");
  const auto asf_path = skeleton_for_amc(amc, asf);
  const mocap::Skeleton s = mocap::read_asf(asf_path);
  const mocap::Motion m = mocap::read_amc(amc, s);
  if (first < 1 || first > m.frame_count())
    throw Error("--first " + std::to_string(first) + ": must be in 1.." + std::to_string(m.frame_count()) + " (the frames of " + amc + ")");
  mocap::Motion r;
  r.frames_per_second = m.frames_per_second / double(every);
  const long kept = (m.frame_count() - first) / every + 1;
  r.channels.resize(kept, m.channels.cols());
  for (long k = 0; k < kept; ++k) {
    r.channels.row(k) = m.channels.row(first - 1 + k * every);
    r.frame_numbers.push_back(k + 1);
  }
  mocap::write_amc(out, r, s);
  std::printf("wrote %s: %ld of %ld frames (every %ld from frame %ld), renumbered 1..%ld\n", out.c_str(), kept,
              m.frame_count(), every, first, kept);
  return 0;
}

}  // namespace tclvm::cli
