#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

// The suite runs on the CPU backend unless a test names a device (or the user runs it with
// TCLVM_DEVICE=opencl): --device auto times devices, and a suite whose CLI and Python runs
// may land on different backends from one run to the next could not compare them bit for
// bit. The device choice's own tests set their spec explicitly. Its cache goes to a folder
// of the build's, never to the user's ~/.cache.
int main(int argc, char* argv[]) {
  setenv("TCLVM_DEVICE", "cpu", /*overwrite=*/0);
  setenv("XDG_CACHE_HOME", TCLVM_TEST_CACHE_HOME, 1);
  return Catch::Session().run(argc, argv);
}
