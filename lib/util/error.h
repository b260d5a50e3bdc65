#pragma once
// The one exception type of tclvm: its message names what was wrong and where
// (file:line, the flag and its accepted values, the matrix and its shape).
#include <stdexcept>
#include <string>

namespace tclvm {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Input that could not be parsed: "<file>:<line>: <what was expected>, got <what was found>".
class ParseError : public Error {
 public:
  ParseError(const std::string& file, long line, const std::string& message)
      : Error(file + ":" + std::to_string(line) + ": " + message), file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }

 private:
  std::string file_;
  long line_;
};

// A numerical failure (a Cholesky that failed even with jitter, a NaN objective).
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace tclvm
