#pragma once
// Runs the built tclvm binary (path from CMake: TCLVM_BINARY), or another program, and
// captures its output; and the check that a command is refused with a clear message.
#include <catch2/catch.hpp>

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

// A run that must have failed, with a stderr that `err` (a Catch string matcher) matches:
// check_failed takes any nonzero exit status, check_refused tclvm::Error's (1).
template <class Matcher>
void check_failed(const Run& r, const Matcher& err) {
  INFO("exit status " << r.status << ", stdout: " << r.out);
  CHECK(r.status != 0);
  CHECK_THAT(r.err, err);
}
template <class Matcher>
void check_refused(const Run& r, const Matcher& err) {
  INFO("exit status " << r.status << ", stdout: " << r.out);
  CHECK(r.status == 1);
  CHECK_THAT(r.err, err);
}

// Runs tclvm with args expecting it to refuse them (check_refused).
template <class Matcher>
void check_tclvm_refuses(const std::vector<std::string>& args, const Matcher& err) {
  std::string command = "tclvm";
  for (const auto& a : args) command += " " + a;
  INFO(command);  // which of a test's refusals failed
  check_refused(run_tclvm(args), err);
}

}  // namespace tclvm::test
