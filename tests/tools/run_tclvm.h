#pragma once
// Runs the built tclvm binary (path from CMake: TCLVM_BINARY), or another program, and
// captures its output.
#include <string>
#include <vector>

namespace tclvm::test {

struct Run {
  int status = -1;     // exit code
  std::string out;     // stdout
  std::string err;     // stderr
};

// Arguments are passed through a shell with single quotes.
Run run_tclvm(const std::vector<std::string>& args);
// Any program, the same way (tests/explorer run Node and Chromium).
Run run_program(const std::string& program, const std::vector<std::string>& args);

}  // namespace tclvm::test
