#include "flag_checks.h"

#include <cmath>

#include "mocap/text.h"
#include "util/error.h"

namespace tclvm::cli {

void check_fps_flag(double fps) {
  if (fps == 0) return;
  if (!(fps > 0 && fps <= kMaxFramesPerSecond) || !std::isfinite(fps))
    throw Error("--fps " + mocap::text::format_double(fps) + ": must be > 0 and finite, at most " +
                std::to_string(static_cast<long>(kMaxFramesPerSecond)) + " (or 0 for the file's or folder's rate)");
  if (fps < kMinFramesPerSecond)
    throw Error("--fps " + mocap::text::format_double(fps) + ": must be at least " +
                mocap::text::format_double(kMinFramesPerSecond) + " frames a second (or 0 for the file's or folder's rate)");
}

}  // namespace tclvm::cli
