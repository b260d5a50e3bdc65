#include "support/paths.h"

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>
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

namespace {
// The directories temp_dir made, removed when the test process exits (the OS often keeps
// /tmp until a reboot: thousands of suite runs' directories piled up). Only by the process
// that made them: a forked child that exits leaves its parent's alone. $TCLVM_KEEP_TEST_DIRS=1
// keeps them, to look at a failure's files.
class MadeDirs {
 public:
  void add(const fs::path& p) {
    std::lock_guard<std::mutex> lock(m_);
    dirs_.push_back(p);
  }
  ~MadeDirs() {
    if (::getpid() != owner_ || env_flag("TCLVM_KEEP_TEST_DIRS")) return;
    for (const fs::path& p : dirs_) {
      std::error_code ec;
      fs::remove_all(p, ec);  // best effort: a test may have made a file unremovable
    }
  }

 private:
  const pid_t owner_ = ::getpid();
  std::mutex m_;
  std::vector<fs::path> dirs_;
};
}  // namespace

fs::path temp_dir(const char* tag) {
  static std::atomic<int> counter{0};
  static MadeDirs made;
  fs::path p = fs::temp_directory_path() /
               ("tclvm-test-" + std::string(tag) + "-" + std::to_string(::getpid()) + "-" +
                std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  made.add(p);
  return p;
}

}  // namespace tclvm::test
