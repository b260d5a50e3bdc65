#include "util/flag_range.h"

#include <limits>

#include "util/error.h"

namespace tclvm {

void check_flag_range(const std::string& flag, long long value, long long lo, long long hi, const std::string& why) {
  if (value < lo || value > hi)
    throw Error("--" + flag + " " + std::to_string(value) + ": must be in [" + std::to_string(lo) + ", " +
                std::to_string(hi) + "]" + (why.empty() ? "" : " (" + why + ")"));
}

unsigned seed_from_flag(long long value, const std::string& flag) {
  check_flag_range(flag, value, 0, std::numeric_limits<unsigned>::max());
  return static_cast<unsigned>(value);
}

}  // namespace tclvm
