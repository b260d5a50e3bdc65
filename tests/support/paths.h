#pragma once
// Where tests find their inputs: the shared CMU data and the project's own fixtures.
#include <filesystem>
#include <optional>

#include "support/skip.h"

namespace tclvm::test {

// $TCLVM_DATA if set, else <project>/../shared/data; nullopt when neither exists.
std::optional<std::filesystem::path> shared_data_dir();

// <project>/tests/fixtures
std::filesystem::path fixtures_dir();

// A fresh, empty temporary directory, removed with its contents when the test process
// exits (kept with $TCLVM_KEEP_TEST_DIRS=1).
std::filesystem::path temp_dir(const char* tag);

}  // namespace tclvm::test

// Use at the top of a test that needs ../shared/data: without it the test is skipped (a
// fresh clone has no CMU data; CTest counts it as skipped), unless TCLVM_REQUIRE_DATA=1
// (CI), where missing data fails the test; with the data the test runs in full.
#define TCLVM_REQUIRE_SHARED_DATA(var)                                                   \
  auto var##_opt = ::tclvm::test::shared_data_dir();                                     \
  if (!var##_opt) {                                                                      \
    if (::tclvm::test::env_flag("TCLVM_REQUIRE_DATA"))                                   \
      FAIL("TCLVM_REQUIRE_DATA=1 but no shared data: set TCLVM_DATA or place ../shared/data"); \
    TCLVM_SKIP("no shared data (set TCLVM_DATA or place ../shared/data)");              \
  }                                                                                      \
  const std::filesystem::path var = *var##_opt
