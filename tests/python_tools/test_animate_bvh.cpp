// tools/animate_bvh.py renders a BVH written by the library (a generated walk).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "mocap/bvh.h"
#include "support/paths.h"
#include "support/python.h"
#include "synth/gait.h"

using namespace tclvm;

TEST_CASE("animate_bvh.py draws a filmstrip and a GIF of a BVH motion", "[tools][python]") {
  const auto py = test::python_with("numpy matplotlib");
  if (!py) TCLVM_SKIP("no python3 with numpy and matplotlib");
  const auto dir = test::temp_dir("animate");
  const auto gait = synth::generate_gait();
  const auto bvh = dir / "walk.bvh";
  mocap::write_bvh(bvh, mocap::motion_to_bvh(gait.skeleton, gait.trials.front().motion));
  const std::string script = (std::filesystem::path(TCLVM_SOURCE_DIR) / "tools" / "animate_bvh.py").string();
  const std::string cmd = *py + " " + script + " " + bvh.string() + " --strip " + (dir / "s.png").string() +
                          " --gif " + (dir / "a.gif").string() + " > " + (dir / "log").string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(std::filesystem::file_size(dir / "s.png") > 10000);
  CHECK(std::filesystem::file_size(dir / "a.gif") > 10000);
  // A truncated file is an error naming the file, not a traceback.
  {
    std::ofstream(dir / "bad.bvh") << "HIERARCHY\nROOT root\n{\n OFFSET 0 0\n";
  }
  const std::string bad = *py + " " + script + " " + (dir / "bad.bvh").string() + " --strip " +
                          (dir / "x.png").string() + " > " + (dir / "err").string() + " 2>&1";
  CHECK(std::system(bad.c_str()) != 0);
  std::ifstream err(dir / "err");
  const std::string text((std::istreambuf_iterator<char>(err)), {});
  CHECK(text.find("bad.bvh") != std::string::npos);
  CHECK(text.find("Traceback") == std::string::npos);
}
