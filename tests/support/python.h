#pragma once
// A Python interpreter with numpy (and, when asked, matplotlib) for tests of the Python
// tools: python3 on PATH first, then Debian's /usr/bin/python3 (a pyenv or venv python3
// on PATH may lack the packages that Debian's python3-numpy installs).
#include <cstdlib>
#include <optional>
#include <string>

namespace tclvm::test {

inline std::optional<std::string> python_with(const std::string& modules) {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(py) + " -c 'import " + modules + "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return std::string(py);
  }
  return std::nullopt;
}

}  // namespace tclvm::test
