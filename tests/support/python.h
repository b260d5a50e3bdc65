#pragma once
// A Python interpreter with numpy (and, when asked, matplotlib) for tests of the Python
// tools, found the way the scripts themselves find one (tools/numpy_python.py: python3 on
// PATH may be a pyenv or venv interpreter without the packages Debian's python3-numpy
// installs for /usr/bin/python3).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

namespace tclvm::test {

// `modules` space-separated, e.g. "numpy matplotlib"; nullopt when no interpreter has them.
inline std::optional<std::string> python_with(const std::string& modules) {
  const auto finder = std::filesystem::path(TCLVM_SOURCE_DIR) / "tools" / "numpy_python.py";
  const std::string cmd = "python3 '" + finder.string() + "' " + modules + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return std::nullopt;
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  if (pclose(p) != 0) return std::nullopt;
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (out.empty()) return std::nullopt;
  return out;
}

}  // namespace tclvm::test
