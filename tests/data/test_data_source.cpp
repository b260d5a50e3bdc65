#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>

#include "data/data_source.h"
#include "support/env.h"
#include "support/paths.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::data;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
// A folder shaped like the CMU data (empty files: the finder checks the layout only).
fs::path fake_cmu35(const fs::path& dir) {
  fs::create_directories(dir / "30fps");
  std::ofstream(dir / "35.asf") << "";
  return dir;
}
}  // namespace

TEST_CASE("data source: the cmu35 folder itself or its parent", "[data_source]") {
  const fs::path root = test::temp_dir("source");
  const fs::path cmu = fake_cmu35(root / "cmu35");
  CHECK(find_cmu35_dir(cmu, "--data") == cmu);
  CHECK(find_cmu35_dir(root, "--data") == root / "cmu35");
}

TEST_CASE("data source: a missing folder names the flag and the path", "[data_source]") {
  CHECK_THROWS_WITH(find_cmu35_dir("/nonexistent/cmu", "--data"),
                    Contains("--data /nonexistent/cmu: no such directory") && Contains("35.asf"));
}

TEST_CASE("data source: a folder without the files lists what was looked for", "[data_source]") {
  const fs::path root = test::temp_dir("source-empty");
  std::ofstream(root / "35.asf") << "";  // skeleton but no 30fps/
  try {
    find_cmu35_dir(root, "TCLVM_DATA");
    FAIL("no error");
  } catch (const Error& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Contains("TCLVM_DATA " + root.string()));
    CHECK_THAT(m, Contains("Looked for " + (root / "35.asf").string()));
    CHECK_THAT(m, Contains((root / "cmu35" / "35.asf").string()));
    CHECK_THAT(m, Contains("missing: " + (root / "30fps").string() + "/ (the 30 fps trials 35_NN.amc)"));
  }
}

TEST_CASE("data source: --data first, then TCLVM_DATA, else the embedded default", "[data_source]") {
  const fs::path a = fake_cmu35(test::temp_dir("source-a"));
  const fs::path b = fake_cmu35(test::temp_dir("source-b"));
  test::ScopedEnv env("TCLVM_DATA");  // restored at the end: later tests read it
  env.unset();
  CHECK_FALSE(resolve_cmu35_dir(std::nullopt).has_value());
  CHECK(resolve_cmu35_dir(a.string()) == a);
  env.set(b.string());
  CHECK(resolve_cmu35_dir(std::nullopt) == b);
  CHECK(resolve_cmu35_dir(a.string()) == a);
  env.set("/nonexistent/env");
  CHECK_THROWS_WITH(resolve_cmu35_dir(std::nullopt), Contains("TCLVM_DATA /nonexistent/env"));
}

TEST_CASE("data source: the test above leaves TCLVM_DATA as it found it", "[data_source]") {
  // Later data tests in the same process read TCLVM_DATA: changing it must not leak.
  test::ScopedEnv outer("TCLVM_DATA");
  outer.set("/some/data");
  {
    test::ScopedEnv inner("TCLVM_DATA");
    inner.unset();
    CHECK(std::getenv("TCLVM_DATA") == nullptr);
  }
  REQUIRE(std::getenv("TCLVM_DATA") != nullptr);
  CHECK(std::string(std::getenv("TCLVM_DATA")) == "/some/data");
}
