// libFuzzer: the ASF reader must answer any bytes with a skeleton or a tclvm::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mocap/skeleton.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto s = tclvm::mocap::parse_asf(std::string(reinterpret_cast<const char*>(data), size), "fuzz.asf");
    (void)tclvm::mocap::format_asf(s);  // a skeleton read must also be writable
  } catch (const tclvm::Error&) {
  }
  return 0;
}
