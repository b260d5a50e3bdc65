#pragma once
// Time limits of the tests that guard complexity or speed (a linear-time reader, a fast
// generator). An instrumented build (AddressSanitizer, as scripts/sanitize.sh and the
// fuzzing build make) runs the same work several times slower, so its limits are scaled: a
// quadratic reader (a minute where the linear one takes a fraction of a second) still
// fails them. The coverage build (scripts/coverage.sh) instruments lib/ at -O1 and says so
// through TCLVM_TIME_LIMIT_SCALE in the environment (5 there): its tests are the Release
// ones, so no compile-time flag can tell.
#include <cstdlib>

namespace tclvm::test {

#if defined(__SANITIZE_ADDRESS__)  // GCC's macro for -fsanitize=address
inline constexpr double kTimeLimitScale = 10;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)  // clang's
inline constexpr double kTimeLimitScale = 10;
#else
inline constexpr double kTimeLimitScale = 1;
#endif
#else
inline constexpr double kTimeLimitScale = 1;
#endif

// `seconds` in an uninstrumented build, scaled in an instrumented one (and by
// $TCLVM_TIME_LIMIT_SCALE, a number >= 1, when set).
inline double time_limit(double seconds) {
  double scale = kTimeLimitScale;
  if (const char* s = std::getenv("TCLVM_TIME_LIMIT_SCALE")) {
    const double v = std::atof(s);
    if (v >= 1) scale *= v;
  }
  return seconds * scale;
}

}  // namespace tclvm::test
