// libFuzzer: the BVH reader must answer any bytes with a BVH or a tclvm::Error, and what
// it reads must go through the BVH forward kinematics.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mocap/bvh.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto b = tclvm::mocap::parse_bvh(std::string(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
    (void)tclvm::mocap::bvh_positions(b);
  } catch (const tclvm::Error&) {
  }
  return 0;
}
