// tools/numpy_python.py: a documented `python3 SCRIPT` works when the python3 first on
// PATH lacks numpy (pyenv, venv), by re-running the script under one that has it.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "mocap/bvh.h"
#include "support/paths.h"
#include "support/python.h"
#include "support/skip.h"
#include "synth/gait.h"

using namespace tclvm;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string tool(const char* name) { return (std::filesystem::path(TCLVM_SOURCE_DIR) / "tools" / name).string(); }

}  // namespace

TEST_CASE("python3 without numpy first on PATH: the scripts re-run under one that has it", "[tools][python]") {
  const auto py = test::python_with("numpy matplotlib");
  if (!py) TCLVM_SKIP("no python3 with numpy and matplotlib");
  const auto dir = test::temp_dir("numpy_python");
  // A python3 that cannot import numpy: the real one without its site packages (-S).
  std::filesystem::create_directories(dir / "bin");
  const auto fake = dir / "bin" / "python3";
  std::ofstream(fake) << "#!/bin/sh\nexec " << *py << " -S \"$@\"\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  const std::string env = "env -u TCLVM_PYTHON -u TCLVM_PYTHON_REEXEC PATH='" + (dir / "bin").string() + ":" +
                          std::getenv("PATH") + "' ";
  if (std::system((env + "python3 -c 'import numpy' > /dev/null 2>&1").c_str()) == 0)
    TCLVM_SKIP(*py << " -S still imports numpy: the fallback cannot be exercised here");
  const auto gait = synth::generate_gait();
  const auto bvh = dir / "walk.bvh";
  mocap::write_bvh(bvh, mocap::motion_to_bvh(gait.skeleton, gait.trials.front().motion));
  const std::string log = (dir / "log").string();
  REQUIRE(std::system((env + "python3 " + tool("animate_bvh.py") + " " + bvh.string() + " --strip " +
                       (dir / "s.png").string() + " > " + log + " 2>&1").c_str()) == 0);
  CHECK(std::filesystem::file_size(dir / "s.png") > 10000);
  CHECK(std::system((env + "python3 " + tool("tclvm_model.py") + " --help > " + log + " 2>&1").c_str()) == 0);
  CHECK(slurp(log).find("usage: tclvm_model.py") != std::string::npos);
}

TEST_CASE("numpy_python.py names the missing modules and the interpreters it tried", "[tools][python]") {
  const auto dir = test::temp_dir("numpy_python_missing");
  const std::string log = (dir / "log").string();
  CHECK(std::system(("python3 " + tool("numpy_python.py") + " no_such_module_tclvm > " + log + " 2>&1").c_str()) !=
        0);
  const std::string text = slurp(log);
  CHECK(text.find("no_such_module_tclvm") != std::string::npos);
  CHECK(text.find("none of these interpreters has them") != std::string::npos);
  CHECK(text.find("Traceback") == std::string::npos);
}
