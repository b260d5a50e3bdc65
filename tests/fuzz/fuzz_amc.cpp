// libFuzzer: the AMC reader, against the generated gait's skeleton, must answer any bytes
// with a motion or a tclvm::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mocap/motion.h"
#include "synth/gait.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const tclvm::mocap::Skeleton skeleton = tclvm::synth::generate_gait().skeleton;
  try {
    const auto m = tclvm::mocap::parse_amc(std::string(reinterpret_cast<const char*>(data), size), "fuzz.amc", skeleton);
    (void)tclvm::mocap::format_amc(m, skeleton);
  } catch (const tclvm::Error&) {
  }
  return 0;
}
