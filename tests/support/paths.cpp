#include "support/paths.h"

#include <atomic>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace tclvm::test {

namespace fs = std::filesystem;

static fs::path source_dir() {
  if (const char* env = std::getenv("TCLVM_SOURCE_DIR")) return env;
  return TCLVM_SOURCE_DIR;
}

std::optional<fs::path> shared_data_dir() {
  if (const char* env = std::getenv("TCLVM_DATA"); env && *env) {
    if (fs::is_directory(env)) return fs::path(env);
    return std::nullopt;
  }
  fs::path p = source_dir() / ".." / "shared" / "data";
  if (fs::is_directory(p)) return fs::canonical(p);
  return std::nullopt;
}

fs::path fixtures_dir() { return source_dir() / "tests" / "fixtures"; }

fs::path temp_dir(const char* tag) {
  static std::atomic<int> counter{0};
  fs::path p = fs::temp_directory_path() /
               ("tclvm-test-" + std::string(tag) + "-" + std::to_string(::getpid()) + "-" +
                std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace tclvm::test
