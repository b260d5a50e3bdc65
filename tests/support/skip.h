#pragma once
// Skipping a test that cannot run here (no CMU data, no OpenCL device, no numpy).
// Catch2 2.13 (Debian 12) has no SKIP, so a skipped test prints a marker line and returns;
// tests/CMakeLists.txt gives every discovered test SKIP_REGULAR_EXPRESSION on the marker,
// so CTest reports it as skipped, not passed, and its summary says how many really ran.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <iostream>
#include <string>

// Keep in sync with SKIP_REGULAR_EXPRESSION in tests/CMakeLists.txt.
#define TCLVM_SKIP_MARKER "TCLVM_TEST_SKIPPED"

namespace tclvm::test {

// True when the variable is set to 1 (CI sets TCLVM_REQUIRE_DATA and TCLVM_REQUIRE_OPENCL):
// then what is missing is a failure, not a skip.
inline bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && std::string(v) == "1";
}

}  // namespace tclvm::test

// Ends the current test case as skipped, saying why (a statement, usable in a macro).
#define TCLVM_SKIP(reason)                                                          \
  do {                                                                              \
    std::cout << TCLVM_SKIP_MARKER ": " << reason << std::endl;                     \
    WARN("skipped: " << reason);                                                    \
    return;                                                                         \
  } while (false)
