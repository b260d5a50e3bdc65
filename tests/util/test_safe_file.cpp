// Writes that fail for real (issue #10): a full disk (a tmpfs of a few kilobytes, as root)
// and a file-size limit (RLIMIT_FSIZE, any user). Either way the error names the file and
// why, the file that was there is unchanged, and no temporary stays behind.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "support/paths.h"
#include "support/text.h"
#include "support/small_tmpfs.h"
#include "util/error.h"
#include "util/safe_file.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}
}  // namespace

TEST_CASE("a write to a full disk names the file, keeps the old one and leaves no temporary", "[util][writes]") {
  tclvm::test::SmallTmpfs disk(64 * 1024);
  if (!disk.mounted()) TCLVM_SKIP(disk.why_not());
  const std::string path = (disk.dir() / "m.tclvm").string();
  tclvm::write_file_atomically(path, "the old model", "model file");
  const std::string big(1 << 20, 'x');  // 1 MiB into 64 KiB
  CHECK_THROWS_WITH(tclvm::write_file_atomically(path, big, "model file"),
                    Contains("model file '" + path + "'") && Contains("No space left on device"));
  CHECK(tclvm::test::read_all(path) == "the old model");
  CHECK(names_in(disk.dir()) == std::vector<std::string>{"m.tclvm"});
  // The space the failed write took is free again: a write that fits still succeeds.
  tclvm::write_file_atomically(path, std::string(32 * 1024, 'y'), "model file");
  CHECK(fs::file_size(path) == 32 * 1024);
}

TEST_CASE("a write past the file-size limit names the file, keeps the old one and leaves no temporary",
          "[util][writes]") {
  const auto dir = tclvm::test::temp_dir("fsize");
  const std::string path = (dir / "page.html").string();
  tclvm::write_file_atomically(path, "the old page", "HTML page");
  // In a child, so that the limit does not outlive the test: 4 KiB per file, and SIGXFSZ
  // ignored so that write() fails with EFBIG instead of killing the process.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    struct rlimit limit {4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    std::signal(SIGXFSZ, SIG_IGN);
    int code = 3;
    try {
      tclvm::write_file_atomically(path, std::string(1 << 16, 'x'), "HTML page");
      code = 1;  // the write went through: no failure to test
    } catch (const tclvm::Error& e) {
      const std::string m = e.what();
      code = m.find("HTML page '" + path + "'") != std::string::npos && m.find("File too large") != std::string::npos
                 ? 0 : 2;
    }
    ::_exit(code);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  INFO("child exit: 0 the right error, 1 no error, 2 an error without the file or the reason");
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(tclvm::test::read_all(path) == "the old page");
  CHECK(names_in(dir) == std::vector<std::string>{"page.html"});
}
