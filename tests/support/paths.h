#pragma once
// Where tests find their inputs: the shared CMU data and the project's own fixtures.
#include <filesystem>
#include <optional>

namespace tclvm::test {

// $TCLVM_DATA if set, else <project>/../shared/data; nullopt when neither exists.
std::optional<std::filesystem::path> shared_data_dir();

// <project>/tests/fixtures
std::filesystem::path fixtures_dir();

// A fresh, empty temporary directory (removed by the OS, not by the test).
std::filesystem::path temp_dir(const char* tag);

}  // namespace tclvm::test

// Use at the top of a test that needs ../shared/data: without it the test warns and
// returns (a fresh user has no CMU data), with it the test runs in full.
#define TCLVM_REQUIRE_SHARED_DATA(var)                                   \
  auto var##_opt = ::tclvm::test::shared_data_dir();                     \
  if (!var##_opt) {                                                      \
    WARN("no shared data (set TCLVM_DATA or place ../shared/data): skipped"); \
    return;                                                              \
  }                                                                      \
  const std::filesystem::path var = *var##_opt
