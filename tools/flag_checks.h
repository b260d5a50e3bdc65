#pragma once
// Range checks of numeric flags, made at the command line before any work, each message
// naming the flag and what it accepts (the library's own checks name internal fields, and
// the option parser lets NaN through a double and wraps nothing: it is all checked here).
#include <string>

#include "util/flag_range.h"

namespace tclvm::cli {

using tclvm::check_flag_range;  // util/flag_range.h, shared with the drivers and the config

// --fps of the motion commands (info, export, view): 0 takes the file's or the folder's
// rate; anything else must be a frame rate in [kMinFramesPerSecond, kMaxFramesPerSecond]
// (1e-308 wrote a BVH Frame Time of 1e308). NaN must not pass as 0 (every comparison with
// it is false).
inline constexpr double kMinFramesPerSecond = 0.01, kMaxFramesPerSecond = 10000;
void check_fps_flag(double fps);

}  // namespace tclvm::cli
