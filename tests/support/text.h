#pragma once
// A file's whole text and a text's lines: how the tests that run a program read what it
// wrote (its log, its CSV, a cache file), and how the tests of file writing compare a
// file's bytes before and after.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tclvm::test {

// Empty when the file cannot be read (the test's own checks then say what is missing).
// Binary: the bytes as they are on disk (a model file's, too).
inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace tclvm::test
